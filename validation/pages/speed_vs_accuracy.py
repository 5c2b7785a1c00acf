"""docs/results/speed_vs_accuracy.md + speed_vs_accuracy.png: every configuration of
validation/scenarios/speed_vs_accuracy.json (the coupled short SPH domain by dp, domain length,
wave source, one-way or two-way, against the full SPH flume with a piston and a damping zone),
for the empty flume and the paper's floating box.

Empty flume, over the last 4 periods: K_D at x = 1, 2, 3 m (those inside the domain) and the
RMS eta error at x = 2 m (1 m in the 2 m domain) over H, the target shifted in time (within half
a period) to the best match (the full flume's phase is the paddle's, not the target's; the
shift is reported, and for the coupled runs the unshifted RMS too). Targets: coupled, the
broker's source at the gauge; two-way, the one-way run's (its own is the SPH surface blended
back); full flume, `full_flume_target` sampled by `wavebroker sample`. Floating box: Ren et al.
(2015) through validation/box_motion.py. Speed: wall time per simulated second, particles (the
largest count of the run), SPH steps, the client's peak memory."""
from __future__ import annotations

from validation import box_motion, metrics, plots, runner
from validation.pages.common import Context, cell, header, missing_line, note_lines, table

WINDOW_PERIODS = 4


def _flume_series(ctx: Context, spec, run, x: float, gauge: str):
    """(t, eta, t_target, target) at one gauge of a flume run (module docstring)."""
    T = ctx.scenario.extra["full_flume_target"]["T"]
    if spec.measure.get("mode") == "full":
        t, z = run.gauges["t"], run.gauges[gauge]
        got = runner.sample(ctx.scenario.extra["full_flume_target"], [x], f"0:{t[-1] + T:g}:0.005",
                            ctx.runs / f"target_x{x:g}.csv")
        tab = got[1][x]
        return t, z - z[0], tab["t"], tab["eta"]  # z - z[0]: the gauge's reading of still water
    t, eta, target = run.series(gauge)
    ref_name = spec.measure.get("reference")
    if ref_name:
        ref = ctx.load(ref_name)
        if ref is None:
            raise LookupError(f"its reference run {ref_name} has not run")
        n = min(len(t), len(ref.series(gauge)[2]))
        t, eta, target = t[:n], eta[:n], ref.series(gauge)[2][:n]
    return t, eta, t, target


def flume_metrics(ctx: Context, spec, run) -> dict:
    T, H = ctx.scenario.extra["full_flume_target"]["T"], ctx.scenario.extra["full_flume_target"]["H"]
    gauges = {g: x for g, x in ctx.scenario.extra["flume_gauges"].items() if x < spec.measure["length"]}
    mid = 2.0 if 2.0 in gauges.values() else 1.0
    out = {"kd": {}, "mid": mid}
    for g, x in gauges.items():
        t, eta, tt, target = _flume_series(ctx, spec, run, x, g)
        sel = t >= t[-1] - WINDOW_PERIODS * T
        sel_t = (tt >= t[-1] - WINDOW_PERIODS * T) & (tt <= t[-1])
        out["kd"][x] = metrics.mean_wave_height(t[sel], eta[sel]) / metrics.mean_wave_height(tt[sel_t], target[sel_t])
        if x == mid:
            rms, shift = metrics.aligned_rms(t[sel], eta[sel], tt, target, T / 2, 0.005)
            out.update(rms=rms / H, shift=shift, rms_raw=float("nan") if spec.measure.get("mode") == "full"
                       else metrics.rms_error(eta[sel], target[sel], H))
    return out


def results(ctx: Context) -> list[dict]:
    out = []
    for spec in ctx.scenario.runs:
        done, m = ctx.done(spec.name), spec.measure
        if done is None:
            continue
        r = {"name": spec.name, "scene": m["scene"], "mode": m.get("mode", "coupled"), "two_way": m.get("two_way", False),
             "source": m["source"], "length": m["length"], "rc": done.rc, "wall": done.wall, "rss": done.max_rss_mib}
        run = ctx.load(spec.name)
        if run is not None:
            r.update(dp=run.dp, steps=run.log.steps, particles=max(run.log.largest_count or 0, run.log.particles or 0),
                     s_per_s=done.wall / float(run.diagnostics["t"][-1]))
            try:
                r.update(flume_metrics(ctx, spec, run) if m["scene"] == "flume" else
                         {"box": box_motion.compare(ctx.run_dir(spec.name), spec.name)})
            except (LookupError, box_motion.ShortRun) as why:
                r["rc"] = f"not measured: {why}"
        out.append(r)
    return out


def _speed_cells(r) -> list[str]:
    return [r["mode"] + (", two-way" if r["two_way"] else ""), r["source"], f"{r['dp']:g}", f"{r['length']:g}",
            str(r["particles"]), str(r["steps"]), f"{r['wall']:.0f}", f"{r['s_per_s']:.1f}", f"{r['rss']:.0f}"]


def flume_table(rs) -> list[str]:
    head = ["configuration", "mode", "source", "dp [m]", "SPH length [m]", "particles", "steps", "wall [s]",
            "wall per simulated s", "peak memory [MiB]", "K_D x=1", "x=2", "x=3", "RMS η / H (aligned; shift [s])",
            "unaligned"]
    rows = []
    for r in rs:
        if r["rc"] != 0:
            rows.append([r["name"], f"failed ({r['rc']})"] + [""] * (len(head) - 2))
            continue
        kd = [cell(r["kd"].get(x)) for x in (1.0, 2.0, 3.0)]
        rows.append([r["name"]] + _speed_cells(r) + kd +
                    [f"{r['rms']:.3f} (x = {r['mid']:g}; {r['shift']:+.3f})", cell(r["rms_raw"])])
    return table(head, rows, 3)


def box_table(rs) -> list[str]:
    head = ["configuration", "mode", "source", "dp [m]", "SPH length [m]", "particles", "steps", "wall [s]",
            "wall per simulated s", "peak memory [MiB]", "heave amp. SPH / exp [m]", "heave err. RMS / max [m]",
            "pitch amp. SPH / exp [°]", "pitch err. RMS / max [°]", "drift SPH / exp [m/s]"]
    rows = []
    for r in rs:
        if r["rc"] != 0:
            rows.append([r["name"], f"failed ({r['rc']})"] + [""] * (len(head) - 2))
            continue
        c = r["box"]
        rows.append([r["name"]] + _speed_cells(r) + [
            f"{c.amplitude['heave'][1]:.4f} / {c.amplitude['heave'][0]:.4f}", f"{c.rms['heave']:.4f} / {c.max['heave']:.4f}",
            f"{c.amplitude['pitch'][1]:.1f} / {c.amplitude['pitch'][0]:.1f}", f"{c.rms['pitch']:.1f} / {c.max['pitch']:.1f}",
            f"{c.drift[1]:.3f} / {c.drift[0]:.3f}"])
    return table(head, rows, 3)


def pareto(points) -> list[int]:
    """Indices of the points no other point beats in both coordinates (smaller is better), by x."""
    keep = [i for i, (x, y) in enumerate(points)
            if not any(x2 <= x and y2 <= y and (x2 < x or y2 < y) for j, (x2, y2) in enumerate(points) if j != i)]
    return sorted(keep, key=lambda i: points[i][0])


def chart(rs, path) -> None:
    plt = plots.pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    panels = [("flume", lambda r: r["rms"], "RMS η error / H at x = 2 m (1 m in the 2 m domain), last 4 periods", "Empty flume"),
              ("box", lambda r: r["box"].rms["heave"], "heave error RMS [m] (against Ren et al. 2015)", "Floating box")]
    style = {("coupled", False): ("o", "C0", "coupled, one-way"), ("coupled", True): ("s", "C2", "coupled, two-way"),
             ("full", False): ("^", "C3", "full SPH flume")}
    for ax, (scene, value, ylabel, title) in zip(axes, panels):
        ok = [r for r in rs if r["scene"] == scene and r["rc"] == 0]
        seen = set()
        for r in ok:
            m, c, lab = style[(r["mode"], r["two_way"])]
            ax.plot(r["s_per_s"], value(r), m, color=c, label=None if lab in seen else lab)
            seen.add(lab)
            ax.annotate(f"{r['source']}, dp {r['dp']:g}, {r['length']:g} m\n{r['particles']} particles",
                        (r["s_per_s"], value(r)), fontsize=7, xytext=(4, 4), textcoords="offset points")
        if ok:
            front = pareto([(r["s_per_s"], value(r)) for r in ok])
            ax.plot([ok[i]["s_per_s"] for i in front], [value(ok[i]) for i in front], "--", color="0.5", label="Pareto front")
        ax.set(xscale="log", xlabel="wall time per simulated second [s]", ylabel=ylabel, title=title)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    plots.save(fig, path)


def render(ctx: Context) -> list[str]:
    rs = results(ctx)
    lines = header(ctx) + [__doc__.split("\n\n", 1)[1].replace("\n", " "), "",
                           "## Empty flume (10 periods; K_D and errors over the last 4)", ""]
    lines += flume_table([r for r in rs if r["scene"] == "flume"])
    lines += ["", "## Floating box (Ren et al. 2015; errors over the measured window after the heave alignment)", ""]
    lines += box_table([r for r in rs if r["scene"] == "box"]) + missing_line(ctx) + [""] + note_lines(ctx)
    if any(r["rc"] == 0 for r in rs):
        chart(rs, ctx.out / "speed_vs_accuracy.png")
        lines += ["", "![Speed against accuracy](speed_vs_accuracy.png)"]
    return lines
