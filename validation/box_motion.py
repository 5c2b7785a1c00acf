"""A floating box's motion against Ren et al. (2015)'s measurement (the paper's section 5).

The measurement covers t = 1.81-8.88 s at 15 Hz: surge [m], heave [m], pitch [deg,
anticlockwise in the x-z plane seen from +y, as body.csv's theta_deg]. Its clock starts with
the paddle, ours with the inlet's ramp, and it has no gauge record of the incoming wave, so the
phase is aligned on the motion itself: the shift tau (simulated at t + tau against measured at
t) maximises the correlation of the heave over the measured window, searched over the shifts
that put the whole window after the ramp has reached the box (the simulated heave's one-period
half range at `fraction_ready` of its steady value) and inside the run; the same shift is
applied to pitch and surge. Surge and heave are measured from each record's own mean over the
first wave period of the window (the measurement's surge origin is not the box's rest
position), pitch as it is. Per motion: amplitude (mean half zero-up-crossing height,
metrics.waves), heave period (mean zero-up-crossing period), surge drift velocity (least-squares
slope), RMS and max |error| over the window.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np

from validation import io, metrics


class ShortRun(Exception):
    """The run does not cover the measured window after its ramp."""


@dataclass
class Comparison:
    label: str
    tau: float       # [s] time shift
    corr: float      # heave correlation at tau
    t: np.ndarray    # measured times [s]
    measured: dict   # motion -> measured series (surge, heave [m], pitch [deg])
    simulated: dict  # motion -> the run's series at t + tau
    amplitude: dict  # heave, pitch -> (measured, simulated)
    rms: dict        # motion -> RMS error
    max: dict        # motion -> max |error|
    period: tuple    # heave period (measured, simulated) [s]
    drift: tuple     # surge drift velocity (measured, simulated) [m/s]
    pitch_mean: tuple  # [deg]


def amplitude(t, y) -> float:
    """Mean half zero-up-crossing height; NaN without a whole wave."""
    h = metrics.wave_heights(t, y)
    return float(0.5 * h.mean()) if h.size else math.nan


def ready_time(t, heave, period: float, fraction: float) -> float:
    """First time the heave's half range over the last period reaches `fraction` of its steady
    value (the median over the last three periods)."""
    half = np.array([0.5 * np.ptp(heave[(t > ti - period) & (t <= ti)]) if ((t > ti - period) & (t <= ti)).sum() > 3
                     else 0.0 for ti in t])
    steady = np.median(half[t > t[-1] - 3 * period])
    ready = np.nonzero(half >= fraction * steady)[0]
    return float(t[ready[0]]) if ready.size else float(t[-1])


def align(te, he, tn, hn, t_ready: float, step: float) -> tuple[float, float]:
    """The shift tau [s] in [t_ready - te[0], tn[-1] - te[-1]] of best heave correlation."""
    lo, hi = t_ready - te[0], tn[-1] - te[-1]
    if hi < lo:
        raise ShortRun(f"the run ({tn[-1]:.2f} s) is too short: the measured window needs "
                       f"{te[-1] - te[0]:.2f} s after the ramp reaches the box at {t_ready:.2f} s")
    best = (-2.0, lo)
    for tau in np.arange(lo, hi + 1e-9, step):
        h = np.interp(te + tau, tn, hn)
        best = max(best, (float(np.corrcoef(h - h.mean(), he - he.mean())[0, 1]), float(tau)))
    return best[1], best[0]


def compare(run_dir, label: str, period: float = 1.2, fraction: float = 0.9, step: float = 0.005,
            data_dir=None) -> Comparison:
    """The run's body.csv against the measurement (module docstring)."""
    b = io.body(run_dir)
    e = io.ren2015(data_dir)
    exp = {"surge": e.surge, "heave": e.heave, "pitch": e.pitch}
    tn = b["t"]
    num = {"surge": b["x"] - b["x"][0], "heave": b["z"] - b["z"][0], "pitch": b["theta_deg"]}
    te = e.t
    t_ready = ready_time(tn, num["heave"] - num["heave"][: max(1, len(tn) // 20)].mean(), period, fraction)
    try:
        tau, corr = align(te, exp["heave"], tn, num["heave"], t_ready, step)
    except ShortRun as why:  # compare over the part of the measurement the run covers
        keep = te <= te[0] + (tn[-1] - t_ready)
        if keep.sum() < 2 * period * 15:
            raise
        print(f"{label}: {why}; compared over t <= {te[keep][-1]:.2f} s only", file=sys.stderr)
        te, exp = te[keep], {k: v[keep] for k, v in exp.items()}
        tau, corr = align(te, exp["heave"], tn, num["heave"], t_ready, step)
    first = te < te[0] + period
    sim = {}
    for key in exp:
        n, x = np.interp(te + tau, tn, num[key]), exp[key]
        if key != "pitch":  # each from its own mean over the first period
            n, x = n - n[first].mean(), x - x[first].mean()
        sim[key], exp[key] = n, x
    err = {k: sim[k] - exp[k] for k in exp}
    return Comparison(
        label, tau, corr, te, exp, sim,
        {k: (amplitude(te, exp[k]), amplitude(te, sim[k])) for k in ("heave", "pitch")},
        {k: float(np.sqrt(np.mean(v * v))) for k, v in err.items()},
        {k: float(np.max(np.abs(v))) for k, v in err.items()},
        (float(metrics.wave_periods(te, exp["heave"]).mean()), float(metrics.wave_periods(te, sim["heave"]).mean())),
        (float(np.polyfit(te, exp["surge"], 1)[0]), float(np.polyfit(te, sim["surge"], 1)[0])),
        (float(exp["pitch"].mean()), float(sim["pitch"].mean())))
