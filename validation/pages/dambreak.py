"""docs/results/dambreak.md + dambreak.png: examples/dambreak_2d (stand-alone) at the dp of
validation/scenarios/dambreak.json. Dimensionless surge front Z = x_front / a against
T = t sqrt(2 g / a) (a the column width; x_front the gauge `front` plus dp/2, the fluid's edge,
so that Z starts at 1) against Koshizuka & Oka (1996) and Martin & Moyce (1952), interpolated
linearly at the measured times; the pressure at the downstream wall gauge over rho g H (no
measurement for this geometry): when the water reaches it and its peak."""
from __future__ import annotations

import math

import numpy as np

from validation import plots
from validation.pages.common import Context, cell, header, note_lines, table

G, RHO0 = 9.81, 1000.0


def front_curve(run, a: float):
    """(T, Z) of a run (module docstring)."""
    g = run.gauges
    return g["t"] * math.sqrt(2 * G / a), (g["front"] + run.dp / 2) / a


def front_errors(T, Z, reference) -> tuple[list[float], float, float]:
    """Z at the reference's times (NaN beyond the run) and RMS, max |Z - Z_ref| over those."""
    zs = [float(np.interp(t, T, Z, right=math.nan)) for t, _ in reference]
    err = [z - zr for z, (_, zr) in zip(zs, reference) if math.isfinite(z)]
    rms = math.sqrt(sum(e * e for e in err) / len(err)) if err else math.nan
    return zs, rms, max((abs(e) for e in err), default=math.nan)


def wall_impact(run, gauge: str, height: float) -> str | None:
    g = run.gauges
    t, p = g["t"], g[gauge]
    ok = np.isfinite(p)
    if not ok.any():
        return None
    scale = math.sqrt(G / height)
    k = int(np.nanargmax(p))
    return (f"water reaches the wall gauge `{gauge}` at t sqrt(g/H) = {t[ok][0] * scale:.3f}; peak "
            f"p / (ρ g H) = {p[k] / (RHO0 * G * height):.2f} at t sqrt(g/H) = {t[k] * scale:.3f}")


def render(ctx: Context) -> list[str]:
    s = ctx.scenario.extra
    a, height, ko, mm = s["column_width"], s["column_height"], s["koshizuka_oka"][1:], s["martin_moyce"]
    plt = plots.pyplot()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5))
    ax1.plot(*zip(*s["koshizuka_oka"]), "ks", label="Koshizuka & Oka 1996 (experiment)")
    ax1.plot(*zip(*mm), "k^", mfc="none", label="Martin & Moyce 1952 (experiment)")
    rows, impacts = [], []
    for spec in ctx.scenario.runs:
        run = ctx.load(spec.name)
        if run is None:
            rows.append([spec.name, ctx.state(spec.name)] + [""] * (len(ko) + 4))
            continue
        T, Z = front_curve(run, a)
        zs, rms, mx = front_errors(T, Z, ko)
        done = ctx.done(spec.name)
        rows.append([spec.name, str(run.log.particles), str(run.log.steps), f"{done.wall:.0f}",
                     f"{run.diagnostics['t'][-1]:.2f}"] + [cell(z) for z in zs] + [cell(rms), cell(mx)])
        ax1.plot(T, Z, label=spec.note or spec.name)
        ax2.plot(run.gauges["t"] * math.sqrt(G / height), run.gauges[s["wall_gauge"]] / (RHO0 * G * height),
                 label=spec.note or spec.name)
        impact = wall_impact(run, s["wall_gauge"], height)
        impacts.append(f"- {spec.name}: {impact or 'no water at the wall gauge'}; "
                       f"fluid removed for leaving the domain: {int(run.diagnostics['excluded'][-1])}.")
    rows.append(["Koshizuka & Oka", "", "", "", ""] + [f"{z:.3f}" for _, z in ko] + ["", ""])
    head = ["run", "particles", "steps", "wall [s]", "t reached [s]"] + [f"Z(T={t:.2f})" for t, _ in ko] + \
        ["RMS vs K&O", "max vs K&O"]
    ax1.set(xlim=(0, 3.3), ylim=(0.9, 4.5), xlabel="T = t sqrt(2g/a)", ylabel="Z = x_front / a",
            title=f"Surge front, a = {a:g} m, column {height / a:g}a high")
    ax1.axhline(4.0, color="0.5", lw=0.8, ls=":")
    ax2.set(xlabel="t sqrt(g/H)", ylabel="p / (ρ g H) at the downstream wall", xlim=(1.2, 4.5),
            title="Downstream wall (no measurement for this geometry)")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    plots.save(fig, ctx.out / "dambreak.png")
    return header(ctx) + [f"Measured data: {s['data_source']}.", ""] + table(head, rows) + [""] + impacts + \
        [""] + note_lines(ctx) + ["", "![Dam break: surge front and wall pressure](dambreak.png)"]
