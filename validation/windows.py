"""A coupled run measured window by window: K_D and RMS error per gauge, mean-level drift,
reflection and decay along x, and the fluid balance; what `report` judges and the flume pages
tabulate.

Windows are whole wave periods counted from t = 0 (so a window's start is a multiple of T), of
`periods` periods each, from the first such start at or after `start` [s] to the last window
that ends inside the record."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from validation import metrics
from validation.rundata import Run


@dataclass
class Window:
    t0: float                 # [s]
    t1: float                 # [s]
    k_d: dict[str, float]     # per gauge [-]
    rms: dict[str, float]     # RMS(eta - target) / H per gauge [-]
    drift: dict[str, float]   # mean(eta - target) per gauge [m]
    heights: dict[str, float]  # mean measured zero-up-crossing height per gauge [m]


def window_starts(t_end: float, period: float, periods: int, start: float) -> list[float]:
    """Starts [s] of the windows of `periods` periods from the first multiple of T at or after
    `start` whose window ends by t_end (a sample interval's slack: the record's last sample is
    one output interval before the end)."""
    span = periods * period
    j0 = math.ceil(start / period - 1e-9)
    out = []
    j = j0
    while (j * period) + span <= t_end + 0.02:
        out.append(j * period)
        j += periods
    return out


def _select(t, t0, t1):
    return (t >= t0 - 1e-6) & (t < t1 - 1e-6)


def window(run: Run, t0: float, t1: float, gauges=None) -> Window:
    """Per-gauge figures over [t0, t1) of a coupled run."""
    w = Window(t0, t1, {}, {}, {}, {})
    for g in gauges or run.gauge_names:
        t, eta, target = run.series(g)
        m = _select(t, t0, t1)
        w.k_d[g] = metrics.k_d(t[m], eta[m], target[m])
        w.rms[g] = metrics.rms_error(eta[m], target[m], run.height)
        e = eta[m] - target[m]
        e = e[np.isfinite(e)]
        w.drift[g] = float(e.mean()) if e.size else math.nan
        w.heights[g] = metrics.mean_wave_height(t[m], eta[m]) if np.all(np.isfinite(eta[m])) else math.nan
    return w


def arrival_all(run: Run, gauges=None) -> float:
    """The latest arrival of the wave at the gauges [s] (rundata.Run.arrival)."""
    return max(run.arrival(g) for g in gauges or run.gauge_names)


def windows(run: Run, periods: int = 4, start: float | None = None, gauges=None) -> list[Window]:
    """The run's windows (module docstring) from `start` (default: the wave's arrival at the
    last gauge)."""
    t_end = float(np.nanmax(run.gauges["t_wg"]))
    s = arrival_all(run, gauges) if start is None else start
    return [window(run, t0, t0 + periods * run.period, gauges)
            for t0 in window_starts(t_end, run.period, periods, s)]


def reflection(run: Run, gauges, t0: float, t1: float, what: str = "eta") -> metrics.Reflection:
    """K_R from the first harmonic at `gauges` over [t0, t1) (metrics.reflection), of the SPH
    surface (what="eta") or of the source's own target (what="target": the method's floor)."""
    etas, xs = [], []
    for g in gauges:
        t, eta, target = run.series(g)
        m = _select(t, t0, t1)
        etas.append((eta if what == "eta" else target)[m])
        xs.append(run.positions[g])
    t, _, _ = run.series(gauges[0])
    return metrics.reflection(t[_select(t, t0, t1)], etas, xs, run.period, run.wavelength)


def reflection_gauges(run: Run, max_amplification: float = 3.0) -> list[str] | None:
    """Gauges for a reflection estimate when none are named: those between WG_in and WG_out,
    else every gauge, whichever set first has a noise amplification (metrics.
    reflection_amplification) of at most `max_amplification`; None when neither has."""
    inner = [g for g in run.gauge_names if g not in ("WG_in", "WG_out")]
    for names in (inner, run.gauge_names):
        if len(names) >= 2:
            xs = [run.positions[g] for g in names]
            if metrics.reflection_amplification(xs, run.wavelength) <= max_amplification:
                return names
    return None


def decay(run: Run, w: Window, gauges=None) -> metrics.Decay:
    """mu [1/m] of K_D(x) = K0 exp(-mu x) over the gauges of a window (metrics.decay_rate on
    K_D: the target's height is the same at every gauge of a regular wave)."""
    names = [g for g in (gauges or run.gauge_names) if g in w.k_d]
    return metrics.decay_rate([run.positions[g] for g in names], [w.k_d[g] for g in names])


@dataclass
class Balance:
    change_min: float   # smallest (count / start - 1) over the record [-]
    change_max: float
    change_end: float
    lost: int           # fluid particles removed for leaving the domain box (not the outlet)
    t_from: float       # [s] the figures cover t >= t_from


def balance(run: Run, t_from: float = 0.0) -> Balance:
    """The fluid particle count against the first row of diagnostics.csv over t >= t_from, and
    the count removed for leaving the domain box by the end (column `excluded`)."""
    d = run.diagnostics
    fluid = d["fluid"]
    sel = d["t"] >= t_from - 1e-9
    rel = fluid[sel] / fluid[0] - 1.0
    lost = int(d["excluded"][-1]) if "excluded" in d else 0
    return Balance(float(rel.min()), float(rel.max()), float(rel[-1]), lost, t_from)
