"""docs/results/flume.md: the coupled empty flume over 30 periods, window by window.

Per run of validation/scenarios/flume.json (its `measure`): in consecutive windows of
`window_periods` periods from `start` [s], K_D at the `kd_gauges`, K_R from the
`reflection_gauges` (and the same analysis of the source's own target there: the method's
floor, K_R = 0 in theory), the RMS eta error at `rms_gauge` over H, the decay rate mu of K_D
along the `decay_gauges`, the largest |window mean of eta - target| at any kd gauge; then the fluid
count over t >= 10 s and over the whole run, and the fluid removed for leaving the domain.
The `speed` run: wall time per simulated second against DualSPHysics' figure."""
from __future__ import annotations

from validation import plots, targets, windows
from validation.pages.common import Context, cell, header, note_lines, table

BALANCE_FROM = 10.0  # [s] the count after the wave has filled the domain (and over the whole run)


def decay_gauges(run, m: dict) -> list[str]:
    """The run's gauges among the scenario's decay gauges (default: the K_D gauges)."""
    return [g for g in m.get("decay_gauges", m["kd_gauges"]) if g in run.positions]


def window_rows(run, m: dict) -> tuple[list[list[str]], dict]:
    """The window table's rows and the counts of windows meeting the targets."""
    kd_g, refl = m["kd_gauges"], m.get("reflection_gauges")
    wins = windows.windows(run, m["window_periods"], m["start"])
    rows, met = [], {"K_D": 0, "K_R": 0, "RMS": 0, "windows": len(wins)}
    for w in wins:
        kd = [w.k_d[g] for g in kd_g]
        k_r = floor = None
        if refl and all(g in run.positions for g in refl):
            k_r = windows.reflection(run, refl, w.t0, w.t1).k_r
            floor = windows.reflection(run, refl, w.t0, w.t1, what="target").k_r
        mu = windows.decay(run, w, decay_gauges(run, m)).mu
        drift = max(abs(w.drift[g]) for g in kd_g)
        rms = w.rms[m["rms_gauge"]]
        met["K_D"] += all(targets.K_D.holds(v) for v in kd)
        met["K_R"] += k_r is not None and targets.K_R.holds(k_r)
        met["RMS"] += targets.RMS_ETA.holds(rms)
        rows.append([f"{w.t0:.1f}-{w.t1:.1f}"] + [cell(v) for v in kd] +
                    [cell(None if k_r is None else 100 * k_r, ".1f"), cell(None if floor is None else 100 * floor, ".2f"),
                     cell(rms), cell(mu, "+.4f"), cell(1e3 * drift, ".2f")])
    return rows, met


def balance_lines(run) -> list[str]:
    late = windows.balance(run, BALANCE_FROM)
    whole = windows.balance(run)
    return [f"- fluid particles for t ≥ {BALANCE_FROM:g} s: {100 * late.change_min:+.2f} … {100 * late.change_max:+.2f} % "
            f"of the start; over the whole run {100 * whole.change_min:+.2f} … {100 * whole.change_max:+.2f} % "
            f"(target {targets.FLUID_COUNT.text}); at the end {100 * whole.change_end:+.2f} %.",
            f"- removed for leaving the domain box (not through the outlet): {whole.lost} (target {targets.LOST.text})."]


def run_section(ctx: Context, spec) -> list[str]:
    lines = ["", f"## {spec.name}", ""]
    run = ctx.load(spec.name)
    if run is None:
        return lines + [ctx.state(spec.name)]
    m = spec.measure
    done = ctx.done(spec.name)
    t_last = float(run.diagnostics["t"][-1])
    lines += [f"{spec.note}. dp = {run.dp:g} m, t = {t_last:.2f} s reached in {done.wall:.0f} s wall "
              f"({done.threads} thread(s)), {run.log.particles} particles at the start; gauges at "
              + ", ".join(f"{g} {x:.2f} m" for g, x in run.positions.items()) + ".", ""]
    rows, met = window_rows(run, m)
    head = ["window [s]"] + [f"K_D {g}" for g in m["kd_gauges"]] + \
        ["K_R [%]", "K_R of the target [%]", f"RMS η {m['rms_gauge']} / H", "μ [1/m]", "max \\|drift\\| [mm]"]
    lines += table(head, rows)
    lines += ["", f"Targets: K_D {targets.K_D.text} at every gauge in {met['K_D']} of {met['windows']} windows; "
              f"K_R {targets.K_R.text} in {met['K_R']}; RMS {targets.RMS_ETA.text} in {met['RMS']}. "
              f"Drift target {targets.DRIFT_DP.text} = {500 * run.dp:g} mm.", ""]
    lines += balance_lines(run)
    if rows:
        fig = ctx.out / f"flume_{spec.name}.png"
        dec = decay_gauges(run, m)
        line = windows.windows(run, m["window_periods"], m["start"], dec)
        plots.kd_along_x(run, line, [windows.decay(run, w, dec) for w in line], fig)
        lines += ["", f"![K_D along the domain, {spec.name}]({fig.name})"]
    return lines


def speed_section(ctx: Context) -> list[str]:
    """The speed run's wall time. No ratio to DualSPHysics: its inlet flume was not run side by
    side (the side-by-side comparison is the dam break's, docs/results/benchmarks.md)."""
    lines = ["", "## Speed", ""]
    run, done = ctx.load("speed"), ctx.done("speed")
    if run is None or run.log.wall is None:
        return lines + [ctx.state("speed")]
    per_s = run.log.wall / run.log.t_end
    k = run.case["coupling"]
    label = f"wavebroker + sph_client, dp {run.dp:g} m, {k['outlet_x'] - k.get('inlet_x', 0.0):g} m"
    rows = [[label, str(run.log.particles), str(done.threads),
             f"{run.log.t_end:.2f}", str(run.log.steps), f"{run.log.wall:.1f}", f"{per_s:.0f}"]]
    return lines + table(["run", "particles", "threads", "simulated [s]", "steps", "wall [s]",
                          "wall per simulated s [s]"], rows)


def render(ctx: Context) -> list[str]:
    s = ctx.scenario
    lines = header(ctx) + ["Runs (examples/flume_2d with the overrides in the scenario file):", ""] + note_lines(ctx)
    lines += ["", f"Windows of {s.runs[0].measure['window_periods']} periods from t = {s.runs[0].measure['start']:g} s; "
              "K_D = mean zero-up-crossing height measured / target (validation/metrics.py); K_R by least squares over "
              f"three gauges (Mansard & Funke 1980), {s.extra.get('reflection_note', '')}; μ fitted to K_D(x) = K0 e^(−μx) "
              f"over the decay gauges ({s.extra.get('decay_note', 'the K_D gauges')}); drift: the window's mean of η − target."]
    for spec in s.runs:
        if not spec.measure.get("speed_only"):
            lines += run_section(ctx, spec)
    return lines + speed_section(ctx)
