"""Wave metrics, one implementation each: zero crossings, wave heights and periods, K_D, RMS
error, harmonic amplitudes, reflection, decay along x, phase-aligned RMS.

Units: times in s, elevations and heights in m, positions and wavelengths in m, decay rates in
1/m; ratios are dimensionless. Every function takes numpy-convertible sequences and returns
floats or numpy arrays; NaN samples are never silently used (see each docstring).

Zero-crossing convention (used by every page and by `report`)
-------------------------------------------------------------
Zero-up-crossing, wave-by-wave analysis about the mean level of the analysed window (IAHR
Working Group on Wave Generation and Analysis 1989, "List of sea-state parameters", J. Waterway
Port Coastal Ocean Eng. 115(6); Goda 2000, "Random Seas and Design of Maritime Structures",
sec. 2.2): the reference level is the mean of the window's samples; a wave runs from one
up-crossing of that level to the next; its height is the highest sample minus the lowest sample
between the two crossings, its period the time between them. A crossing lies between samples
k-1 and k when s[k-1] < 0 <= s[k] (s = eta - level); its time is interpolated linearly. The
partial waves before the first and after the last crossing are not counted.

Discretisation, for a sine of height H and period T sampled every dt: a height is exact when a
sample falls on the crest and on the trough, and otherwise low by at most H (1 - cos(pi dt/T))
(the extreme falls at most dt/2 from a sample); a crossing time is off by at most
|eta''| dt^2 / (8 |eta'|) at the crossing, which is zero for a sine crossed at its own mean
(eta'' = 0 there) and grows with the distance of the level from the mean of the oscillation.

The broker's live checks (wave_sources/zero_crossing.hpp) cross z = 0, the still-water level,
not the window's mean; the two agree when the mean level does not drift.
"""
from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import numpy as np


class Wave(NamedTuple):
    """One zero-up-crossing wave: crossing times [s], crest and trough [m] (absolute levels)."""
    t_start: float
    t_end: float
    crest: float
    trough: float

    @property
    def height(self) -> float:
        return self.crest - self.trough

    @property
    def period(self) -> float:
        return self.t_end - self.t_start


def _finite_pair(t, eta):
    t = np.asarray(t, dtype=float)
    eta = np.asarray(eta, dtype=float)
    if t.shape != eta.shape:
        raise ValueError(f"t and eta differ in length ({t.size} and {eta.size})")
    keep = np.isfinite(t) & np.isfinite(eta)
    return t[keep], eta[keep]


def zero_up_crossings(t, eta, level: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Up-crossings of `level` (default: the mean of the finite samples): their interpolated
    times [s] and the index k of the first sample at or above the level after each one.
    Non-finite samples are dropped first."""
    t, eta = _finite_pair(t, eta)
    if eta.size < 2:
        return np.empty(0), np.empty(0, dtype=int)
    s = eta - (eta.mean() if level is None else level)
    k = np.nonzero((s[:-1] < 0.0) & (s[1:] >= 0.0))[0] + 1
    times = t[k - 1] - s[k - 1] * (t[k] - t[k - 1]) / (s[k] - s[k - 1])
    return times, k


def waves(t, eta, level: float | None = None) -> list[Wave]:
    """The whole zero-up-crossing waves of the record (module docstring's convention)."""
    t, eta = _finite_pair(t, eta)
    times, k = zero_up_crossings(t, eta, level)
    out = []
    for j in range(len(k) - 1):
        seg = eta[k[j]:k[j + 1]]
        out.append(Wave(float(times[j]), float(times[j + 1]), float(seg.max()), float(seg.min())))
    return out


def wave_heights(t, eta) -> np.ndarray:
    """Zero-up-crossing heights [m] of the whole waves, in time order."""
    return np.array([w.height for w in waves(t, eta)])


def wave_periods(t, eta) -> np.ndarray:
    """Zero-up-crossing periods [s] of the whole waves, in time order."""
    return np.array([w.period for w in waves(t, eta)])


def mean_wave_height(t, eta) -> float:
    """Mean zero-up-crossing height [m]; NaN when the record holds no whole wave."""
    h = wave_heights(t, eta)
    return float(h.mean()) if h.size else math.nan


def k_d(t, measured, target) -> float:
    """K_D = mean zero-up-crossing height of `measured` / that of `target` over the same
    samples (each about its own mean level); NaN when either has no whole wave, or when a
    measured sample is not finite (a gauge that lost the surface has no height)."""
    measured = np.asarray(measured, dtype=float)
    if not np.all(np.isfinite(measured)):
        return math.nan
    h_t = mean_wave_height(t, target)
    return mean_wave_height(t, measured) / h_t if h_t > 0 else math.nan


def rms_error(measured, target, height: float) -> float:
    """RMS of (measured - target) over `height` [-], over the samples where both are finite;
    NaN when there are none."""
    e = np.asarray(measured, dtype=float) - np.asarray(target, dtype=float)
    e = e[np.isfinite(e)]
    return float(np.sqrt(np.mean(e * e)) / height) if e.size else math.nan


def whole_periods(t, period: float) -> np.ndarray:
    """Mask of the samples that make up whole periods from t[0]: the largest m with m periods
    inside the record, each sample once (the window [t0, t0 + m T) of a record sampled every dt
    ends dt before t0 + m T). The samples must be uniform in time."""
    t = np.asarray(t, dtype=float)
    if t.size < 2:
        return np.zeros(t.size, dtype=bool)
    dt = t[1] - t[0]
    m = math.floor((t[-1] + dt - t[0]) / period + 1e-6)
    return t < t[0] + m * period - 0.5 * dt


def harmonic(t, eta, period: float, n: int = 1) -> complex:
    """Complex amplitude A_n of the n-th harmonic of `period` over the whole periods from t[0]:
    A_n = 2 mean(eta e^{i n omega t}), omega = 2 pi / T, so eta ~ Re(A_n e^{-i n omega t}) and
    |A_n| is the amplitude [m]. Exact to round-off for a T-periodic signal sampled uniformly
    with more than 2 n samples per period (discrete orthogonality of the Fourier modes); the
    samples must be uniform and finite."""
    t = np.asarray(t, dtype=float)
    eta = np.asarray(eta, dtype=float)
    keep = whole_periods(t, period)
    if not keep.any():
        raise ValueError("the record is shorter than one period")
    omega = 2.0 * math.pi / period
    tt, e = t[keep], eta[keep]
    return complex(2.0 * np.mean((e - e.mean()) * np.exp(1j * n * omega * tt)))


def harmonic_amplitudes(t, eta, period: float, n_max: int) -> np.ndarray:
    """|A_1| ... |A_n_max| [m], the amplitudes at the frequencies n / T (see `harmonic`)."""
    return np.array([abs(harmonic(t, eta, period, n)) for n in range(1, n_max + 1)])


class Reflection(NamedTuple):
    a_incident: float   # [m] first-harmonic amplitude of the wave travelling towards +x
    a_reflected: float  # [m] that of the wave travelling towards -x
    residual: float     # |M a - A| / |A| of the least-squares fit [-] (0 with two gauges)

    @property
    def k_r(self) -> float:
        """Reflection coefficient K_R = a_R / a_I [-]."""
        return self.a_reflected / self.a_incident


def reflection(t, etas: Sequence, xs: Sequence[float], period: float, wavelength: float) -> Reflection:
    """Incident and reflected first-harmonic amplitudes from two or more gauges at `xs` [m]
    over the whole periods of the record: the complex amplitudes A_p (see `harmonic`) are
    fitted by least squares to A_p = a_I e^{i k x_p} + a_R e^{-i k x_p}, k = 2 pi / wavelength.
    With two gauges this is Goda & Suzuki (1976), "Estimation of incident and reflected waves
    in random wave experiments", Proc. 15th ICCE; with three or more it is the least-squares
    method of Mansard & Funke (1980), "The measurement of incident and reflected spectra using
    a least squares method", Proc. 17th ICCE. Singular when the gauge spacing is a multiple of
    L/2; Mansard & Funke advise L/10 < x12 < L/5 and L/6 < x13 < L/3 (x13 not L/5 or 3L/10)."""
    if len(etas) != len(xs) or len(xs) < 2:
        raise ValueError("reflection needs two or more gauges, one position each")
    amps = np.array([harmonic(t, e, period) for e in etas])
    k = 2.0 * math.pi / wavelength
    x = np.asarray(xs, dtype=float)
    m = np.stack([np.exp(1j * k * x), np.exp(-1j * k * x)], axis=1)
    sol, *_ = np.linalg.lstsq(m, amps, rcond=None)
    res = float(np.linalg.norm(m @ sol - amps) / np.linalg.norm(amps))
    return Reflection(float(abs(sol[0])), float(abs(sol[1])), res)


def reflection_amplification(xs: Sequence[float], wavelength: float) -> float:
    """How much a gauge layout amplifies noise in the fitted a_R of `reflection`, against an
    ideal layout of as many gauges: sqrt(N [(M^H M)^-1]_RR) = sqrt(N^2 / (N^2 - |S|^2)),
    S = sum_p e^{2 i k x_p} [-]. 1 when the e^{+-ikx} columns are orthogonal; infinite when the
    gauges sit a multiple of L/2 apart (the singular layouts above)."""
    x = np.asarray(xs, dtype=float)
    n = x.size
    s = abs(np.sum(np.exp(2j * (2.0 * math.pi / wavelength) * x)))
    return math.inf if n * n - s * s <= 1e-12 * n * n else math.sqrt(n * n / (n * n - s * s))


class Decay(NamedTuple):
    mu: float         # [1/m] decay rate of H(x) = H0 exp(-mu x)
    h0: float         # [m] the fit's height at x = 0
    mu_stderr: float  # [1/m] standard error of mu (NaN with two points)


def decay_rate(xs: Sequence[float], heights: Sequence[float]) -> Decay:
    """Least-squares fit of ln H = ln H0 - mu x over the finite, positive heights [m] at
    positions xs [m]. A reflected wave K_R modulates H(x) by about +-K_R with period L/2, so
    with gauges spread over less than a wavelength mu carries an error of order K_R / span."""
    x = np.asarray(xs, dtype=float)
    h = np.asarray(heights, dtype=float)
    keep = np.isfinite(h) & (h > 0) & np.isfinite(x)
    x, y = x[keep], np.log(h[keep])
    if x.size < 2:
        return Decay(math.nan, math.nan, math.nan)
    a = np.stack([np.ones_like(x), -x], axis=1)
    (ln_h0, mu), *_ = np.linalg.lstsq(a, y, rcond=None)
    err = math.nan
    if x.size > 2:
        r = y - a @ np.array([ln_h0, mu])
        s2 = float(r @ r) / (x.size - 2)
        err = math.sqrt(s2 / float(np.sum((x - x.mean()) ** 2)))
    return Decay(float(mu), float(math.exp(ln_h0)), err)


def aligned_rms(t, eta, t_target, target, max_shift: float, step: float) -> tuple[float, float]:
    """min over shifts s in [-max_shift, max_shift] (every `step` s) of RMS(eta(t) -
    target(t + s)) [m], target linearly interpolated, and the best s [s]: for runs whose phase
    is not the target's (a piston's wave against a theory's). NaN samples of eta are left out."""
    t, eta = _finite_pair(t, eta)
    best = (math.inf, 0.0)
    for s in np.arange(-max_shift, max_shift + 0.5 * step, step):
        e = eta - np.interp(t + s, t_target, target)
        best = min(best, (float(np.sqrt(np.mean(e * e))), float(s)))
    return best
