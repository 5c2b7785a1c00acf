"""validation/metrics.py against analytic signals; tolerances are the sampling's (each test says
which), never fitted to the result."""
import math

import numpy as np
import pytest

from validation import metrics
from validation.tests import signals


@pytest.mark.parametrize("case", signals.wave_cases(), ids=lambda c: c["name"])
def test_heights_and_periods_match_the_shared_test_vectors(case):
    t, eta = signals.signal(case["signal"])
    h, p = metrics.wave_heights(t, eta), metrics.wave_periods(t, eta)
    assert len(h) == len(case["expected"]["heights"])
    np.testing.assert_allclose(h, case["expected"]["heights"], rtol=0, atol=case["height_tol"])
    np.testing.assert_allclose(p, case["expected"]["periods"], rtol=0, atol=case["period_tol"])


def test_off_grid_heights_are_never_above_the_true_height():
    # a sampled extreme cannot exceed the true one: the discretisation error has one sign
    case = next(c for c in signals.wave_cases() if c["name"] == "sine_off_grid")
    t, eta = signals.signal(case["signal"])
    assert np.all(metrics.wave_heights(t, eta) <= 0.08 + 1e-15)


def test_a_record_without_a_whole_wave_has_no_mean_height():
    t = np.linspace(0, 0.5, 51)
    assert math.isnan(metrics.mean_wave_height(t, np.sin(2 * math.pi * t)))


def test_non_finite_samples_are_left_out_of_the_crossings():
    t = np.arange(0, 6, 0.01)
    eta = 0.05 * np.sin(2 * math.pi * t)
    eta[::7] = np.nan  # dropped, not read as a level
    h = metrics.wave_heights(t, eta)
    assert len(h) == 4  # up-crossings at t = 1 ... 5 s (the one at t = 0 has no sample before it)
    # the crest sample may be among those dropped: at worst the next one, 0.01 s = T/100 away
    assert np.all(h >= 0.1 * math.cos(2 * math.pi * 0.01)) and np.all(h <= 0.1 + 1e-15)


def test_k_d_is_the_ratio_of_mean_heights():
    case = signals.wave_cases()[0]
    t, target = signals.signal(case["signal"])
    assert metrics.k_d(t, 0.9 * target + 0.2, target) == pytest.approx(0.9, abs=1e-12)  # round-off
    bad = target.copy()
    bad[10] = np.nan
    assert math.isnan(metrics.k_d(t, bad, target))  # a gauge that lost the surface has no K_D


def test_rms_error_of_a_sine_error_over_whole_periods():
    t = np.arange(0, 12, 0.012)  # 10 periods of T = 1.2 s, 100 samples each
    target = 0.05 * np.cos(2 * math.pi * t / 1.2)
    measured = target + 0.004 * np.sin(2 * math.pi * t / 1.2)
    # mean of sin^2 over whole periods of uniform samples is 1/2 exactly (round-off)
    assert metrics.rms_error(measured, target, 0.1) == pytest.approx(0.004 / math.sqrt(2) / 0.1, abs=1e-12)


def test_harmonic_amplitudes_of_a_stokes_like_signal():
    T, dt = 1.2, 0.012
    t = 3.0 + dt * np.arange(1000)
    eta = 0.02 + 0.05 * np.cos(2 * math.pi * t / T - 0.4) + 0.01 * np.cos(4 * math.pi * t / T + 1.1) \
        + 0.002 * np.cos(6 * math.pi * t / T - 2.0)
    a = metrics.harmonic_amplitudes(t, eta, T, 4)
    # uniform samples over whole periods, 100 per period: the Fourier modes are orthogonal
    np.testing.assert_allclose(a, [0.05, 0.01, 0.002, 0.0], rtol=0, atol=1e-13)
    # eta = a cos(omega t - phi) has A_1 = a e^{i phi} (eta = Re(A_1 e^{-i omega t}))
    assert np.angle(metrics.harmonic(t, eta, T)) == pytest.approx(0.4, abs=1e-12)


def test_whole_periods_keeps_each_sample_once():
    t = np.arange(0, 5.0, 0.01)  # 4.99 s of samples: 4 whole periods of T = 1.2 s
    keep = metrics.whole_periods(t, 1.2)
    assert keep.sum() == 480 and t[keep][-1] == pytest.approx(4.79)


@pytest.mark.parametrize("xs", [[1.6, 1.8, 2.1], [1.6, 1.8], [0.5, 1.1, 1.9, 2.6, 3.3]], ids=["three", "two", "five"])
def test_reflection_recovers_incident_and_reflected_amplitudes(xs):
    T, L, dt = 1.2, 1.99, 0.012
    t = dt * np.arange(1200)  # 12 whole periods
    etas = [signals.progressive(x, t, 0.05, T, L, 0.3) + signals.progressive(-x, t, 0.004, T, L, 1.7)
            + 0.01 * np.cos(2 * (2 * math.pi / L * x - 2 * math.pi / T * t)) + 0.001 for x in xs]
    r = metrics.reflection(t, etas, xs, T, L)
    # exact model, orthogonal harmonics over whole periods: round-off only
    assert r.a_incident == pytest.approx(0.05, abs=1e-12)
    assert r.a_reflected == pytest.approx(0.004, abs=1e-12)
    assert r.k_r == pytest.approx(0.08, abs=1e-10)
    assert r.residual < 1e-10


def test_reflection_layout_at_half_wavelengths_is_singular():
    assert math.isinf(metrics.reflection_amplification([1.0, 1.0 + 0.995, 1.0 + 1.99], 1.99))
    assert metrics.reflection_amplification([0.0, 0.4975], 1.99) == pytest.approx(1.0)  # L/4 apart: orthogonal


def test_decay_rate_recovers_mu():
    x = np.array([0.16, 1.0, 2.0, 3.0, 3.84])
    d = metrics.decay_rate(x, 0.1 * np.exp(-0.03 * x))
    assert d.mu == pytest.approx(0.03, abs=1e-12) and d.h0 == pytest.approx(0.1, rel=1e-12)
    assert d.mu_stderr < 1e-12  # exact data
    assert math.isnan(metrics.decay_rate([1.0], [0.1]).mu)


def test_decay_rate_of_noisy_heights_within_its_standard_error():
    rng = np.random.default_rng(7)  # fixed seed
    x = np.linspace(0, 4, 17)
    d = metrics.decay_rate(x, 0.1 * np.exp(-0.03 * x) * (1 + 0.01 * rng.standard_normal(x.size)))
    assert abs(d.mu - 0.03) < 4 * d.mu_stderr


def test_aligned_rms_finds_the_shift():
    T = 1.2
    t = np.arange(0, 6, 0.01)
    target_t = np.arange(0, 8, 0.005)
    target = 0.05 * np.cos(2 * math.pi * target_t / T)
    eta = 0.05 * np.cos(2 * math.pi * (t + 0.1) / T)
    rms, shift = metrics.aligned_rms(t, eta, target_t, target, T / 2, 0.005)
    assert shift == pytest.approx(0.1, abs=1e-9)
    # linear interpolation of the 200 Hz target: at most a (omega dt)^2 / 8
    assert rms <= 0.05 * (2 * math.pi / T * 0.005) ** 2 / 8
