"""docs/results/floating_box.md + floating_box.png: the paper's floating box (section 5) against
Ren et al. (2015)'s measured surge, heave and pitch (validation/box_motion.py for the alignment
and the figures), one row per run of validation/scenarios/floating_box.json; the figure is the
paper's figure 9 (motions and their errors against the measurement)."""
from __future__ import annotations

from validation import box_motion, plots, targets
from validation.pages.common import Context, header, note_lines, table

HEAD = ["run", "particles", "wall [s]", "shift τ [s] (corr.)", "heave amp. exp / SPH [m]", "heave RMS / max err. [m]",
        "pitch amp. exp / SPH [°]", "pitch mean exp / SPH [°]", "pitch RMS / max err. [°]",
        "heave period exp / SPH [s]", "surge drift exp / SPH [m/s]", "surge RMS / max err. [m]"]


def comparisons(ctx: Context) -> list[tuple]:
    """(spec, done, Comparison or the reason there is none) per run."""
    a = ctx.scenario.extra.get("analysis", {})
    out = []
    for spec in ctx.scenario.runs:
        run = ctx.load(spec.name)
        if run is None:
            out.append((spec, None, ctx.state(spec.name)))
            continue
        try:
            c = box_motion.compare(ctx.run_dir(spec.name), spec.note or spec.name, a.get("wave_period", 1.2),
                                   a.get("fraction_ready", 0.9), a.get("shift_step", 0.005))
        except box_motion.ShortRun as why:
            c = str(why)
        out.append((spec, run, c))
    return out


def row(name: str, run, c) -> list[str]:
    """A table row of a run named `name` (its rundata.Run) and its Comparison (or why none)."""
    if isinstance(c, str):
        return [name, c] + [""] * (len(HEAD) - 2)
    wall = run.log.wall
    return [name if c.label == name else f"{name} ({c.label})", str(run.log.particles), f"{wall:.0f}" if wall else "–",
            f"{c.tau:.3f} ({c.corr:.3f})",
            f"{c.amplitude['heave'][0]:.4f} / {c.amplitude['heave'][1]:.4f}", f"{c.rms['heave']:.4f} / {c.max['heave']:.4f}",
            f"{c.amplitude['pitch'][0]:.2f} / {c.amplitude['pitch'][1]:.2f}",
            f"{c.pitch_mean[0]:.2f} / {c.pitch_mean[1]:.2f}", f"{c.rms['pitch']:.2f} / {c.max['pitch']:.2f}",
            f"{c.period[0]:.3f} / {c.period[1]:.3f}", f"{c.drift[0]:.4f} / {c.drift[1]:.4f}",
            f"{c.rms['surge']:.4f} / {c.max['surge']:.4f}"]


def figure(results, path) -> None:
    plt = plots.pyplot()
    fig, ax = plt.subplots(6, 1, figsize=(9, 13), sharex=True)
    for k, (key, lab) in enumerate([("heave", "heave [m]"), ("pitch", "pitch [°]"), ("surge", "surge [m]")]):
        ax[k].plot(results[0].t, results[0].measured[key], "k.", ms=4, label="experiment (Ren et al. 2015)")
        for c in results:
            ax[k].plot(c.t, c.simulated[key], lw=1.2, label=c.label)
            ax[k + 3].plot(c.t, c.simulated[key] - c.measured[key], lw=1.2, label=c.label)
        ax[k].set_ylabel(lab)
        ax[k + 3].set_ylabel("error " + lab)
    for axis, t in ((ax[3], targets.BOX_HEAVE_MAX), (ax[4], targets.BOX_PITCH_MAX)):
        axis.axhline(t.high, color="r", ls=":", lw=1, label=f"{t.text} (paper)")
        axis.axhline(-t.high, color="r", ls=":", lw=1)
    for axis in ax:
        axis.grid(alpha=0.3)
    for k in (0, 3, 4):
        ax[k].legend(fontsize=8, loc="upper right")
    ax[5].set_xlabel("time of the measurement [s] (SPH shifted by τ)")
    fig.suptitle("Floating box (paper section 5): coupled SPH against the measurement")
    plots.save(fig, path)


def render(ctx: Context) -> list[str]:
    results = comparisons(ctx)
    lines = header(ctx) + [box_motion.__doc__.split("\n\n", 1)[1].strip().replace("\n", " "), ""]
    lines += table(HEAD, [row(spec.name, run, c) for spec, run, c in results]) + ["", f"Paper's bars: {targets.BOX_HEAVE_MAX.source}; "
                                                        f"{targets.BOX_PITCH_MAX.source}.", ""] + note_lines(ctx)
    done = [c for _, _, c in results if not isinstance(c, str)]
    if done:
        figure(done, ctx.out / "floating_box.png")
        lines += ["", "![Floating box against Ren et al. 2015](floating_box.png)"]
    return lines
