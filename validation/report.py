"""`python3 -m validation report RUN_DIR`: the picture and the verdict of any sph_client run.

Writes into RUN_DIR: gauges.png (each gauge against its target), kd_along_x.png (K_D along the
domain per window; coupled runs), body.png (body motions; runs with a body), fluid.png (the
fluid count), and verdict.txt, which it also prints: one line per check with the figure, the
target (validation/targets.py) and PASS, FAIL or N/A (not measurable in this run, with why).

Coupled runs are measured in windows of 4 wave periods (2 when no 4-period window fits) from
the first whole period after the wave has reached every gauge (rundata.Run.arrival); the fluid
count over the same span (the whole run when there is no window, and for stand-alone runs).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from validation import io, plots, rundata, targets, windows

PASS, FAIL, NA = "PASS", "FAIL", "N/A"


@dataclass
class Check:
    name: str
    figure: str
    target: targets.Target | None
    status: str

    def line(self) -> str:
        target = f"target {self.target.text}" if self.target else ""
        return f"{self.name:<28} {self.figure:<56} {target:<34} {self.status}"


def _status(target: targets.Target, *values: float) -> str:
    return PASS if all(target.holds(v) for v in values) else FAIL


def _worst(wins, field: str, far_from: float):
    """(value, gauge, window) of the per-gauge figure farthest from `far_from`."""
    best = None
    for w in wins:
        for g, v in getattr(w, field).items():
            if math.isfinite(v) and (best is None or abs(v - far_from) > abs(best[0] - far_from)):
                best = (v, g, w)
    return best


def _span(w) -> str:
    return f"{w.t0:.1f}-{w.t1:.1f} s"


def kd_check(wins) -> Check:
    vals = [v for w in wins for v in w.k_d.values()]
    if not wins or not all(math.isfinite(v) for v in vals):
        why = "no window after the wave's arrival" if not wins else "a gauge has no whole wave"
        return Check("K_D at every gauge", why, targets.K_D, NA if not wins else FAIL)
    v, g, w = _worst(wins, "k_d", 1.0)
    fig = f"{min(vals):.3f}-{max(vals):.3f} (worst {g} {v:.3f}, {_span(w)})"
    return Check("K_D at every gauge", fig, targets.K_D, _status(targets.K_D, *vals))


def rms_check(wins) -> Check:
    if not wins:
        return Check("RMS eta error / H", "no window after the wave's arrival", targets.RMS_ETA, NA)
    v, g, w = _worst(wins, "rms", 0.0)
    return Check("RMS eta error / H", f"{v:.3f} (worst: {g}, {_span(w)})", targets.RMS_ETA,
                 _status(targets.RMS_ETA, v))


def drift_check(run: rundata.Run, wins) -> Check:
    if not wins:
        return Check("mean-level drift", "no window after the wave's arrival", targets.DRIFT_DP, NA)
    v, g, w = _worst(wins, "drift", 0.0)
    fig = f"{1e3 * v:+.2f} mm = {v / run.dp:+.3f} dp ({g}, {_span(w)})"
    return Check("mean-level drift", fig, targets.DRIFT_DP, _status(targets.DRIFT_DP, abs(v) / run.dp))


def reflection_check(run: rundata.Run, wins) -> Check:
    gauges = windows.reflection_gauges(run)
    if not wins or gauges is None:
        why = "no window after the wave's arrival" if not wins else \
            "no gauge set spaced for a reflection fit (gauges near multiples of L/2)"
        return Check("reflection K_R", why, targets.K_R, NA)
    k_r = [windows.reflection(run, gauges, w.t0, w.t1).k_r for w in wins]
    over = f"largest of {len(k_r)} windows" if len(k_r) > 1 else "one window"
    fig = f"{100 * max(k_r):.1f} % ({over}; {', '.join(gauges)})"
    return Check("reflection K_R", fig, targets.K_R, _status(targets.K_R, *k_r))


def balance_checks(run: rundata.Run, t_from: float) -> list[Check]:
    """The fluid count over t >= t_from (coupled: the measured windows, after the wave front has
    filled the domain: while it comes in, the count follows its mass; stand-alone: the whole
    run) and the fluid removed for leaving the domain over the whole run."""
    if run.diagnostics is None:
        return [Check("fluid particle count", "no diagnostics.csv", targets.FLUID_COUNT, NA)]
    b, whole = windows.balance(run, t_from), windows.balance(run)
    span = f"for t >= {t_from:.1f} s" if t_from > 0 else "over the run"
    count = Check("fluid particle count", f"{100 * b.change_min:+.2f} ... {100 * b.change_max:+.2f} % {span} "
                  f"(whole run {100 * whole.change_min:+.2f} ... {100 * whole.change_max:+.2f} %)", targets.FLUID_COUNT,
                  _status(targets.FLUID_COUNT, b.change_min, b.change_max))
    lost = Check("fluid lost from the domain", f"{whole.lost} particles", targets.LOST, _status(targets.LOST, whole.lost))
    return [count, lost]


def measured_windows(run: rundata.Run):
    """The report's windows (module docstring) and their periods."""
    for periods in (4, 2):
        wins = windows.windows(run, periods)
        if wins:
            return wins, periods
    return [], 0


def checks(run: rundata.Run) -> tuple[list[Check], list, int]:
    """Every check of the run, the windows measured and their length in periods."""
    wins, periods = measured_windows(run) if run.coupled else ([], 0)
    out = []
    if run.coupled:
        out += [kd_check(wins), rms_check(wins), reflection_check(run, wins), drift_check(run, wins)]
    return out + balance_checks(run, wins[0].t0 if wins else 0.0), wins, periods


def overall(cs: list[Check]) -> str:
    if any(c.status == FAIL for c in cs):
        return FAIL
    return PASS if all(c.status == PASS for c in cs) else "INCOMPLETE"


def describe(run: rundata.Run, wins, periods: int) -> str:
    t = run.diagnostics["t"] if run.diagnostics is not None else None
    reached = f"t = 0-{t[-1]:.2f} s" if t is not None else "no diagnostics"
    head = f"{'coupled' if run.coupled else 'stand-alone'} run of case {run.case.get('name', '?')}, " \
           f"dp = {run.case.get('dp', '?')} m, {reached}"
    if not run.coupled:
        return head
    src = f"source {run.source.get('kind', '?')}, H = {run.height} m, T = {run.period} s"
    if not wins:
        return f"{head}; {src}; the wave reaches the last gauge at {windows.arrival_all(run):.2f} s"
    n = f"{len(wins)} window" + ("s" if len(wins) > 1 else "")
    return f"{head}; {src}; {n} of {periods} periods from {wins[0].t0:.1f} s " \
           f"(the wave reaches the last gauge at {windows.arrival_all(run):.2f} s)"


def figures(run: rundata.Run, wins) -> list[Path]:
    d = run.path
    out = []
    if run.gauges is not None:
        out.append(plots.gauges(run, d / "gauges.png"))
    if run.coupled and wins:
        out.append(plots.kd_along_x(run, wins, [windows.decay(run, w) for w in wins], d / "kd_along_x.png"))
    if io.body_files(d):
        out.append(plots.bodies(d, d / "body.png"))
    if run.diagnostics is not None:
        out.append(plots.fluid(run, d / "fluid.png"))
    return out


def report(run_dir) -> tuple[str, str]:
    """Writes the figures and verdict.txt into run_dir; returns (overall status, verdict text)."""
    run = rundata.load(run_dir)
    if run.gauges is None and run.diagnostics is None:
        raise FileNotFoundError(f"{run_dir}: no gauges.csv or diagnostics.csv: not a run directory")
    cs, wins, periods = checks(run)
    figs = figures(run, wins)
    status = overall(cs)
    failed = sum(c.status == FAIL for c in cs)
    lines = [f"verdict: {status} ({failed} of {len(cs)} checks failed) for {run_dir}",
             describe(run, wins, periods), ""] + [c.line() for c in cs] + \
            ["", "figures: " + ", ".join(p.name for p in figs)]
    text = "\n".join(lines) + "\n"
    (Path(run_dir) / "verdict.txt").write_text(text)
    return status, text


def main(run_dir) -> int:
    status, text = report(run_dir)
    print(text, end="")
    return 0 if status != FAIL else 1
