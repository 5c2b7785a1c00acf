"""docs/results/fnpf.md + fnpf_*.png: the bundled FNPF model through `wavebroker sample`
(validation/scenarios/fnpf.json; no SPH):

streamfunction  examples/fnpf_flume/fnpf.json (20 m flume) at x = 9 m over the last 10 of 30
                periods against its stream-function target: first-harmonic amplitude and phase,
                zero-crossing height, second harmonic, u under the crest per level, reflection
                (three gauges, least squares; and the envelope's (max - min) / (max + min) over
                5-13 m), mean level and its drift between 10-period windows.
shoaling        an Airy wave over a 1:100 slope: first-harmonic amplitude along x against the
                linear shoaling coefficient.
bar             Beji & Battjes' submerged bar: harmonics 1-4 at the stations (no measurement to
                compare with: the series are written beside the page).
"""
from __future__ import annotations

import json

import numpy as np

from validation import metrics, paths, plots, runner, targets, wave_theory
from validation.pages.common import Context, header, table


def _sample(ctx: Context, name: str, spec: dict, xs, t: str, z=()):
    """runner.sample cached in the page's runs folder; None under --report-only without a cache."""
    cache = ctx.runs / f"{name}.csv"
    if ctx.report_only and not runner.sampled(cache):
        return None
    return runner.sample(spec, xs, t, cache, z)


def _window(tab, t0, t1):
    t = tab["t"]
    m = (t >= t0 - 1e-9) & (t < t1 - 1e-9)
    return t[m], {k: v[m] for k, v in tab.columns.items()}


def _crest_u(t, u_model, u_target, period, t0, n):
    """Mean over n periods from t0 of each period's largest u, model over target."""
    peaks = []
    for p in range(n):
        s = (t >= t0 + p * period - 1e-9) & (t < t0 + (p + 1) * period - 1e-9)
        peaks.append((np.nanmax(u_model[s]), np.nanmax(u_target[s])))
    m, tg = np.mean(peaks, axis=0)
    return m / tg


def streamfunction_figures(c: dict, model, target) -> dict:
    """The figures of the streamfunction part from the sampled model and target at the gauges."""
    T, (t0, t1) = c["period"], c["window"]
    g, ge = model[c["analysis_x"]], target[c["analysis_x"]]
    t, w = _window(g, t0, t1)
    _, we = _window(ge, t0, t1)
    a, at = metrics.harmonic(t, w["eta"], T), metrics.harmonic(t, we["eta"], T)
    _, first = _window(g, *c["first_window"])
    us = [k for k in g.names() if k.startswith("u@")]
    n = round((t1 - t0) / T)
    refl = metrics.reflection(t, [_window(model[x], t0, t1)[1]["eta"] for x in c["gauges"]], c["gauges"], T,
                              c["wavelength"])
    return {"amp": abs(a) / abs(at), "target_amp": abs(at), "phase": -np.angle(a / at) / (2 * np.pi) * 100,
            "height": metrics.mean_wave_height(t, w["eta"]) / metrics.mean_wave_height(t, we["eta"]),
            "a2": abs(metrics.harmonic(t, w["eta"], T, 2)) / abs(metrics.harmonic(t, we["eta"], T, 2)),
            "u": [_crest_u(t, w[u], we[u], T, t0, n) for u in us],
            "k_r": refl.k_r, "mean": 1e3 * w["eta"].mean(), "drift": 1e3 * (w["eta"].mean() - first["eta"].mean())}


def streamfunction(ctx: Context) -> list[str]:
    c = ctx.scenario.extra["streamfunction"]
    spec = json.loads((paths.ROOT / c["spec"]).read_text())
    t = f"0:{c['t_end']}:{spec['dt']}"
    got = _sample(ctx, "streamfunction", spec, c["gauges"], t, c["levels"])
    ref = _sample(ctx, "streamfunction_target", spec["target"], c["gauges"], t, c["levels"])
    env_x = list(np.arange(c["envelope"][0], c["envelope"][1] + 1e-9, c["envelope"][2]))
    env = _sample(ctx, "streamfunction_envelope", spec, env_x, f"{c['window'][0]}:{c['t_end']}:{spec['dt']}")
    lines = ["## Stream-function wave in the 20 m flume", ""]
    if got is None or got[1] is None or ref is None or ref[1] is None or env is None or env[1] is None:
        return lines + ["not run" if got is None else f"failed: {(got or ref or env)[2]}"]
    f = streamfunction_figures(c, got[1], ref[1])
    amps = np.array([abs(metrics.harmonic(env[1][x]["t"], env[1][x]["eta"], c["period"])) for x in env_x])
    kr_env = (amps.max() - amps.min()) / (amps.max() + amps.min())
    rows = [["first-harmonic amplitude / target", f"{f['amp']:.4f}", targets.FNPF_HEIGHT.text],
            ["zero-crossing height / target", f"{f['height']:.4f}", targets.FNPF_HEIGHT.text],
            ["phase error [% of T] (negative: the model's wave comes later)", f"{f['phase']:+.2f}", targets.FNPF_PHASE.text],
            ["second harmonic / target", f"{f['a2']:.4f}", ""],
            [f"u under the crest / target, z = {c['levels'][0]:g}..{c['levels'][-1]:g} m",
             f"{min(f['u']):.4f} .. {max(f['u']):.4f}", targets.FNPF_U_CREST.text],
            [f"reflection, three gauges ({', '.join(f'{x:g}' for x in c['gauges'])} m)", f"{100 * f['k_r']:.2f} %",
             targets.FNPF_REFLECTION.text],
            [f"reflection, envelope {c['envelope'][0]:g}-{c['envelope'][1]:g} m", f"{100 * kr_env:.2f} %",
             targets.FNPF_REFLECTION.text],
            ["mean level over the window [mm]", f"{f['mean']:+.2f}", ""],
            ["mean level drift against the 10 periods before [mm]", f"{f['drift']:+.3f}", targets.FNPF_DRIFT.text],
            [f"wall time, {c['t_end']:g} s, {len(c['gauges'])} gauges x {len(c['levels'])} levels [s]", f"{got[0]:.1f}", ""]]
    lines += [f"`{c['spec']}` (dx = {spec['dx']} m, {spec['levels']} levels, dt = {spec['dt']} s); analysis at "
              f"x = {c['analysis_x']:g} m over t = {c['window'][0]:g}-{c['window'][1]:g} s; wavelength for the "
              f"reflection fit {c['wavelength']} m ({c['wavelength_note']}).", ""]
    lines += table(["quantity", "value", "target (FNPF issue 6)"], rows) + ["", c["oceanwave3d"] + ".", ""]
    _streamfunction_plot(c, got[1], ref[1], f, env_x, amps / f["target_amp"], ctx.out / "fnpf_streamfunction.png")
    return lines + ["![](fnpf_streamfunction.png)"]


def _streamfunction_plot(c, model, target, f, env_x, env_rel, path) -> None:
    plt = plots.pyplot()
    fig, ax = plt.subplots(1, 3, figsize=(15, 4))
    g, ge = model[c["analysis_x"]], target[c["analysis_x"]]
    s = g["t"] >= c["t_end"] - 3 * c["period"] - 1e-9
    ax[0].plot(g["t"][s], g["eta"][s], label="FNPF")
    ax[0].plot(ge["t"][s], ge["eta"][s], "--", label="stream function")
    ax[0].set(xlabel="t [s]", ylabel=f"η at x = {c['analysis_x']:g} m [m]")
    ax[0].legend()
    ax[1].plot(f["u"], c["levels"], "o-")
    ax[1].axvspan(targets.FNPF_U_CREST.low, targets.FNPF_U_CREST.high, alpha=0.2)
    ax[1].set(xlabel="u under the crest / target", ylabel="z [m]")
    ax[2].plot(env_x, env_rel, ".-")
    ax[2].set(xlabel="x [m]", ylabel="first-harmonic amplitude / target")
    plots.save(fig, path)


def shoaling(ctx: Context) -> list[str]:
    c = ctx.scenario.extra["shoaling"]
    xs = list(np.arange(c["gauges"][0], c["gauges"][1] + 1e-9, c["gauges"][2]))
    got = _sample(ctx, "shoaling", c["spec"], xs, c["t"])
    lines = ["", "## Linear shoaling over a 1:100 slope", ""]
    if got is None or got[1] is None:
        return lines + ["not run" if got is None else f"failed: {got[2]}"]
    (x0, x1), h0, h1, T = c["slope"], c["depth"], c["shallow_depth"], c["period"]

    def depth(x):
        return h0 if x <= x0 else (h1 if x >= x1 else h0 + (h1 - h0) * (x - x0) / (x1 - x0))
    amp = {x: abs(metrics.harmonic(got[1][x]["t"], got[1][x]["eta"], T)) for x in xs}
    a0 = np.mean([amp[x] for x in xs if x <= c["reference_x"]])
    rows = [(x, depth(x), amp[x] / a0, wave_theory.shoaling_coefficient(T, h0, depth(x))) for x in xs]
    err = max(abs(r[2] / r[3] - 1) for r in rows)
    lines += [f"Airy H = {c['spec']['target']['H']} m, T = {T} s; depth {h0} m, slope from x = {x0:g} m to {h1} m at "
              f"x = {x1:g} m; dx = {c['spec']['dx']} m, {c['spec']['levels']} levels, dt = {c['spec']['dt']} s; first-harmonic "
              f"amplitude over t = {c['t']} relative to its mean over x ≤ {c['reference_x']:g} m, against K_s = sqrt(c_g0 / c_g).",
              "", f"Largest deviation from K_s: {100 * err:.2f} % ({got[0]:.0f} s wall).", ""]
    lines += table(["x [m]", "h [m]", "a / a0", "K_s", "ratio"],
                   [[f"{x:.1f}", f"{h:.3f}", f"{r:.4f}", f"{k:.4f}", f"{r / k:.4f}"] for x, h, r, k in rows], 0)
    plt = plots.pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot([r[0] for r in rows], [r[2] for r in rows], "o", label="FNPF")
    ax.plot([r[0] for r in rows], [r[3] for r in rows], "-", label="linear K_s")
    ax.set(xlabel="x [m]", ylabel="a / a0")
    ax.legend()
    plots.save(fig, ctx.out / "fnpf_shoaling.png")
    return lines + ["", "![](fnpf_shoaling.png)"]


def bar_depth(xb: float) -> float:
    """Beji & Battjes' bathymetry at their x [m]: 0.4 m, a 1:20 rise from 6 to 12 m up to 0.1 m,
    flat to 14 m, a 1:10 fall to 17 m."""
    if xb <= 6 or xb >= 17:
        return 0.4
    if xb <= 12:
        return 0.4 - 0.3 * (xb - 6) / 6
    return 0.1 if xb <= 14 else 0.1 + 0.3 * (xb - 14) / 3


def bar(ctx: Context) -> list[str]:
    c = ctx.scenario.extra["bar"]
    xs = [x + c["shift"] for x in c["stations"]]
    got = _sample(ctx, "bar", c["spec"], xs, c["t"])
    lines = ["", "## The submerged bar of Beji & Battjes (1993)", ""]
    if got is None or got[1] is None:
        return lines + ["not run" if got is None else f"failed: {got[2]}"]
    rows, series = [], {}
    for xb, x in zip(c["stations"], xs):
        t, w = _window(got[1][x], c["window_from"], float("inf"))
        a = 1e3 * metrics.harmonic_amplitudes(t, w["eta"], c["period"], 4)
        series[xb] = (t, w["eta"])
        rows.append([f"{xb:.1f}", f"{bar_depth(xb):.3f}"] + [f"{v:.2f}" for v in a] + [f"{a[1] / a[0]:.3f}"])
    lines += [f"{c['note']}. dx = {c['spec']['dx']} m, {c['spec']['levels']} levels, dt = {c['spec']['dt']} s; harmonic "
              f"amplitudes over t ≥ {c['window_from']:g} s at the stations (Beji & Battjes' x; model x = station + "
              f"{c['shift']:g} m). {got[0]:.0f} s wall.", ""]
    lines += table(["station x [m]", "depth [m]", "a1 [mm]", "a2 [mm]", "a3 [mm]", "a4 [mm]", "a2/a1"], rows, 0)
    t = next(iter(series.values()))[0]
    with open(ctx.out / "fnpf_bar_gauges.csv", "w") as f:
        f.write("t [s]," + ",".join(f"eta@{x:g} [m]" for x in c["stations"]) + "\n")
        for i in range(len(t)):
            f.write(f"{t[i]:.5f}," + ",".join(f"{series[x][1][i]:.6e}" for x in c["stations"]) + "\n")
    return lines + ["", "Series at the stations: [fnpf_bar_gauges.csv](fnpf_bar_gauges.csv)."]


def render(ctx: Context) -> list[str]:
    return header(ctx) + streamfunction(ctx) + shoaling(ctx) + bar(ctx)
