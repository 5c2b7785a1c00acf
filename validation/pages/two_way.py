"""docs/results/two_way.md + two_way_profiles.png (validation/scenarios/two_way.json).

A scene where two-way coupling matters: the paper's floating box held in surge and pitch, heaving
against a linear damper (a power take-off) that takes energy out of the wave. One-way, the
FNPF far field never learns of it; two-way, the wave that leaves the SPH domain goes on in the
FNPF model; the full SPH flume (piston, damping zone) is the reference.

Per run, over the scenario's `window` [s]: the mean zero-up-crossing wave height at gauges in
the SPH domain, and beyond it in the FNPF model's recorded surface (coupled) or the SPH flume
itself (full); the box's heave amplitude and the PTO's mean power c w^2. The figure is the
paper's figure 10: the free surface at the end of the run, FNPF one-way and two-way and the
two-way SPH surface (the top fluid particle, z + dp/2, in bins of 2 dp), mask shaded."""
from __future__ import annotations

import numpy as np

from validation import io, metrics, plots
from validation.pages.common import Context, cell, header, note_lines, table


def height(t, y, window) -> float:
    sel = (t >= window[0]) & (t <= window[1])
    return metrics.mean_wave_height(t[sel], y[sel])


def run_cells(ctx: Context, spec) -> list[str]:
    """Heights inside and beyond the SPH domain, heave amplitude and PTO power of one run."""
    window, c = ctx.scenario.extra["window"], ctx.scenario.extra["pto_damping"]
    run = ctx.load(spec.name)
    if run is None:
        return [spec.name, ctx.state(spec.name), "", "", ""]
    m = spec.measure
    if "full_gauges" in m:
        t = run.gauges["t"]
        heights = {x: height(t, run.gauges[g], window) for g, x in m["full_gauges"].items()}
        x0, x1 = ctx.scenario.extra["sph_domain"]
        inside = {x: h for x, h in heights.items() if x0 <= x <= x1}
        beyond = ", ".join(f"{x:g} m: {cell(h, '.4f')} (SPH)" for x, h in heights.items() if not x0 <= x <= x1)
    else:
        inside = {x: height(*run.series(g)[:2], window) for g, x in m["sph_gauges"].items()}
        xs, ts, eta = io.fnpf_record(ctx.run_dir(spec.name) / "fnpf_eta.h5")
        beyond = ", ".join(f"{x:g} m: {cell(height(ts, eta[:, int(np.argmin(np.abs(xs - x)))], window), '.4f')} (FNPF)"
                           for x in m["fnpf_x"])
    b = io.body(ctx.run_dir(spec.name))
    sel = (b["t"] >= window[0]) & (b["t"] <= window[1])
    return [spec.name, ", ".join(f"{x:g} m: {cell(h, '.4f')}" for x, h in inside.items()), beyond,
            cell(height(b["t"], b["z"], window) / 2, ".4f"), cell(float(c * np.mean(b["w"][sel] ** 2)), ".2f")]


def sph_surface(snapshot, dp: float, depth: float):
    """x [m] and eta [m] of the top fluid particle's z + dp/2 in bins of 2 dp."""
    _, a = snapshot
    fluid = a["kind"] == 0
    x, z = a["Points"][fluid, 0], a["Points"][fluid, 2]
    edges = np.arange(x.min(), x.max() + 2 * dp, 2 * dp)
    idx = np.digitize(x, edges)
    keep = [k for k in range(1, len(edges)) if np.any(idx == k)]
    return (np.array([0.5 * (edges[k - 1] + edges[k]) for k in keep]),
            np.array([z[idx == k].max() + 0.5 * dp - depth for k in keep]))


def profiles(ctx: Context, path) -> str | None:
    """The paper's figure 10 from the one-way and two-way runs; a line of what it shows, or None."""
    one, two = ctx.load("pto_one_way"), ctx.load("pto_two_way")
    if one is None or two is None:
        return None
    x1, t1, e1 = io.fnpf_record(ctx.run_dir("pto_one_way") / "fnpf_eta.h5")
    x2, t2, e2 = io.fnpf_record(ctx.run_dir("pto_two_way") / "fnpf_eta.h5")
    t_end = float(t2[-1])
    k1, k2 = int(np.argmin(np.abs(t1 - t_end))), int(np.argmin(np.abs(t2 - t_end)))
    snap = io.snapshot_near(ctx.run_dir("pto_two_way"), t_end)
    k = two.case["coupling"]
    plt = plots.pyplot()
    fig, ax = plt.subplots(figsize=(11, 3.8))
    ax.plot(x1, e1[k1], color="C0", lw=1.2, label="FNPF, one-way")
    ax.plot(x2, e2[k2], color="C3", lw=1.2, label="FNPF, two-way")
    if snap is not None:
        xs, es = sph_surface(snap, two.dp, k["depth"])
        ax.plot(xs, es, ".", color="k", ms=2, label=f"SPH, two-way (t = {snap[0]:.2f} s)")
    if k["two_way"].get("mask"):
        ax.axvspan(*k["two_way"]["mask"], color="0.85", label="mask (not coupled back)")
    for x in (k.get("inlet_x", 0.0), k["outlet_x"]):
        ax.axvline(x, color="0.5", ls=":")
    ax.set(xlim=(x1[0], x1[-1]), ylim=(-0.09, 0.09), xlabel="x [m] (SPH domain between the dotted lines)",
           ylabel="η [m]", title=f"Free surface at t = {t2[k2]:.2f} s: FNPF and SPH, one-way against two-way")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=4, loc="lower left")
    plots.save(fig, path)
    down = (x1 > k["outlet_x"]) & (x1 < k["outlet_x"] + 4.0)
    return (f"two-way − one-way FNPF surface over {k['outlet_x']:g}-{k['outlet_x'] + 4:g} m at t = {t2[k2]:.2f} s: "
            f"RMS {np.sqrt(np.mean((e2[k2][down] - np.interp(x2[down], x1, e1[k1])) ** 2)):.4f} m")


def render(ctx: Context) -> list[str]:
    w = ctx.scenario.extra["window"]
    rows = [run_cells(ctx, r) for r in ctx.scenario.runs]
    lines = header(ctx) + [" ".join(__doc__.split("\n\n")[1:]).replace("\n", " "), "",
                           f"Mean zero-up-crossing wave height [m] over t = {w[0]:g}-{w[1]:g} s:", ""]
    lines += table(["run", "in the SPH domain (x: H)", "beyond it (x: H)", "heave amplitude [m]", "PTO power [W/m]"],
                   rows, align="lllrr") + [""] + note_lines(ctx)
    line = profiles(ctx, ctx.out / "two_way_profiles.png")
    if line:
        lines += ["", line + ".", "", "![Free-surface profiles one-way and two-way](two_way_profiles.png)"]
    return lines
