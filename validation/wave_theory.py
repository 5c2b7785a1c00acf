"""Linear wave theory and the breaking limit, for placing runs and reading them: dispersion,
group velocity, the period of a relative depth, Fenton's H_max, the linear shoaling
coefficient. Units: m, s; g = 9.81 m/s^2 (the solver's and the broker's)."""
from __future__ import annotations

import math

G = 9.81


def wavenumber(period: float, depth: float) -> float:
    """k [1/m] of the linear dispersion relation omega^2 = g k tanh(k d), by Newton's method."""
    omega = 2.0 * math.pi / period
    k = max(omega * omega / G, omega / math.sqrt(G * depth))
    for _ in range(100):
        f = G * k * math.tanh(k * depth) - omega * omega
        df = G * math.tanh(k * depth) + G * k * depth / math.cosh(k * depth) ** 2
        step = f / df
        k -= step
        if abs(step) < 1e-14 * k:
            break
    return k


def group_velocity(period: float, depth: float) -> float:
    """c_g = (omega / k) (1 + 2kd / sinh 2kd) / 2 [m/s]."""
    k = wavenumber(period, depth)
    return 0.5 * (2.0 * math.pi / period / k) * (1.0 + 2.0 * k * depth / math.sinh(2.0 * k * depth))


def period_for_kd(kd: float, depth: float) -> float:
    """The period [s] whose linear wavenumber gives relative depth kd: T = 2 pi / sqrt(g k tanh kd)."""
    k = kd / depth
    return 2.0 * math.pi / math.sqrt(G * k * math.tanh(kd))


def h_max(wavelength: float, depth: float) -> float:
    """The highest steady wave [m] of a wavelength in a depth: Fenton (1990), "Nonlinear wave
    theories", The Sea 9A, eq. 32 (as wave_sources/validity.hpp)."""
    lp = wavelength / depth
    return depth * (0.141063 * lp + 0.0095721 * lp ** 2 + 0.0077829 * lp ** 3) / (
        1 + 0.078834 * lp + 0.0317567 * lp ** 2 + 0.0093407 * lp ** 3)


def shoaling_coefficient(period: float, depth0: float, depth: float) -> float:
    """Linear shoaling K_s = sqrt(c_g(d0) / c_g(d)) [-] (energy flux conserved)."""
    return math.sqrt(group_velocity(period, depth0) / group_velocity(period, depth))
