"""docs/results/plan_check.md: each scene of validation/scenarios/plan_check.json planned by
`wavebroker plan` and its proposal run as a coupled case (cases.case_for_plan: the proposal's
dp, SPH domain, buffer layers, gauge offset, wave theory and coupling step on
examples/flume_2d) for 10 periods; over the last 4, K_D at the five gauges and the RMS eta
error at L/2 over H, against what the plan promises (its accuracy.expected), and the wall time
per simulated second against its estimate."""
from __future__ import annotations

import json

from validation.pages.common import Context, cell, header, last_periods, table


def row(ctx: Context, spec) -> list[str]:
    name = spec.name
    run = ctx.load(name)
    done = ctx.done(name)
    if done is None:
        return [name, "not run"] + [""] * 8
    p = _plan_of(ctx, name)
    w = p["wave"]
    scene = f"{name} (H {w['H']} m, T {w['T']} s, d {w['depth']} m)"
    est = p["estimate"]
    cells = [scene, p["theory"]["kind"], f"{p['sph']['dp']:.4g}", f"{p['sph']['inlet_x']:.3g} .. {p['sph']['outlet_x']:.3g}"]
    if run is None:
        return cells + [f"{est['particles']} / –", f"{est['wall_s_per_simulated_second']:.1f} / –",
                        f"stopped (rc {done.rc})", "", _promise(p), "NO"]
    m = spec.measure
    win = last_periods(run, m["last_periods"], m["kd_gauges"])
    kds = [win.k_d[g] for g in m["kd_gauges"]]
    rms = win.rms[m["rms_gauge"]]
    t_reached = float(run.diagnostics["t"][-1])
    e = p["accuracy"]["expected"]
    if e is None:
        verdict = "–"
    else:
        met = all(e["K_D"][0] <= k <= e["K_D"][1] for k in kds) and rms <= e["eta_rms_over_H"]
        verdict = "yes" if met else "NO"
    return cells + [f"{est['particles']} / {run.log.largest_count or run.log.particles}",
                    f"{est['wall_s_per_simulated_second']:.1f} / {done.wall / t_reached:.1f}",
                    ", ".join(cell(k) for k in kds), cell(rms), _promise(p), verdict]


def _promise(p: dict) -> str:
    e = p["accuracy"]["expected"]
    return "none" if e is None else f"K_D {e['K_D'][0]}-{e['K_D'][1]}, RMS <= {e['eta_rms_over_H']} H"


def _plan_of(ctx: Context, name: str) -> dict:
    """The plan behind a run, as the runner left it beside the case (plan.json)."""
    return json.loads((ctx.run_dir(name) / "plan.json").read_text())


def render(ctx: Context) -> list[str]:
    head = ["scene", "theory", "dp [m]", "SPH domain [m]", "particles (plan / run)",
            "wall s per simulated s (plan / run)", "K_D WG_in, L/4, L/2, 3L/4, WG_out", "RMS η error at L/2 / H",
            "promise", "met"]
    lines = header(ctx) + [__doc__.split(":", 1)[1].strip().replace("\n", " "), ""]
    lines += table(head, [row(ctx, r) for r in ctx.scenario.runs], 2)
    specs = {r.name: r.case["args"]["spec"] for r in ctx.scenario.runs}
    return lines + ["", "Scenes (`wavebroker plan --spec`): " + "; ".join(f"{n}: `{json.dumps(s)}`" for n, s in specs.items())]
