// Irregular sea: the spectral densities integrate to what their definitions say, the
// discretisation and a long synthetic record give back Hs and Tp, seeds reproduce, and the
// kinematics satisfy the linear boundary-value problem (to the order Wheeler stretching allows).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "common/json_fields.hpp"
#include "wave_sources/irregular_wave.hpp"
#include "wave_sources/wave_spectrum.hpp"

namespace wavebroker::waves {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;

// A laboratory sea in the paper's flume: d = 0.4 m, Hs = 0.08 m, Tp = 1.2 s (kp d ~ 1.5).
IrregularWaveParams lab_sea() {
  IrregularWaveParams p;
  p.Hs = 0.08;
  p.Tp = 1.2;
  p.depth = 0.4;
  return p;
}

// The same sea in deep water (d = 5 m: kp d ~ 14, kd ~ 126 at 3 f_p, so short components lose
// their Q term and drop out of the lower levels in u_profile) and a long swell in shallow
// water (Tp = 5 s in d = 0.4 m: kd ~ 0.25 at the peak, the direct sinh branch of w).
IrregularWaveParams deep_sea() {
  IrregularWaveParams p = lab_sea();
  p.depth = 5.0;
  return p;
}
IrregularWaveParams shallow_swell() {
  IrregularWaveParams p = lab_sea();
  p.Tp = 5.0;
  return p;
}

/// Integral of S over omega in (0, inf) by composite Simpson in u = ln(omega/omega_p) on
/// [ln 0.05, ln 400]: below 0.05 omega_p, S < exp(-1.25 * 20^4); above 400 omega_p the omega^-5
/// tail holds 5/64 Hs^2 400^-4 = 3e-12 Hs^2, i.e. 5e-11 of Hs^2/16.
double integral(const JonswapSpectrum& s) {
  const int n = 40000;  // even
  const double u0 = std::log(0.05), u1 = std::log(400.0), h = (u1 - u0) / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double omega = s.omega_p() * std::exp(u0 + i * h);
    const double weight = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += weight * s.density(omega) * omega;  // d omega = omega du
  }
  return sum * h / 3.0;
}

/// Same over a band [f0, f1] Hz, Simpson in omega.
double band_integral(const JonswapSpectrum& s, double f0, double f1) {
  const int n = 40000;
  const double w0 = 2 * kPi * f0, h = 2 * kPi * (f1 - f0) / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double weight = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += weight * s.density(w0 + i * h);
  }
  return sum * h / 3.0;
}

TEST(WaveSpectrum, PiersonMoskowitzIntegratesToHsSquaredOver16) {
  // m0 = Hs^2/16 exactly for S_PM (substitute y = 5/4 (omega_p/omega)^4: the integral is
  // Hs^2/16 * int_0^inf e^-y dy).
  for (double Tp : {0.8, 1.2, 10.0}) {
    const auto pm = pierson_moskowitz(0.08, Tp);
    const double m0 = integral(pm);
    EXPECT_NEAR(m0 / (0.08 * 0.08 / 16), 1.0, 1e-6) << "Tp = " << Tp;
  }
}

TEST(WaveSpectrum, JonswapNormalisationKeepsM0NearHsSquaredOver16) {
  // A_gamma = 1 - 0.287 ln(gamma) is DNV-RP-C205's approximate normalisation (§3.5.5.3).
  // Quadrature (this integral, cross-checked by an independent Python trapezoid sum):
  // m0 / (Hs^2/16) = 1.0024 for gamma = 3.3 and 0.9825 for gamma = 7.
  const double ref = 0.08 * 0.08 / 16;
  const double r33 = integral(JonswapSpectrum{0.08, 1.2, 3.3}) / ref;
  const double r7 = integral(JonswapSpectrum{0.08, 1.2, 7.0}) / ref;
  std::printf("[ info ] JONSWAP m0/(Hs^2/16): gamma 3.3 -> %.5f, gamma 7 -> %.5f\n", r33, r7);
  EXPECT_NEAR(r33, 1.0, 0.02);
  EXPECT_NEAR(r33, 1.0024, 2e-4);
  EXPECT_NEAR(r7, 1.0, 0.02);
}

TEST(WaveSpectrum, JonswapShapeAtThePeak) {
  // At omega = omega_p the peak factor is gamma^1, so S_J / S_PM = A_gamma gamma (eq. 3.5.5.2).
  const JonswapSpectrum j{0.08, 1.2, 3.3};
  const double wp = j.omega_p();
  EXPECT_NEAR(j.density(wp) / j.pm_density(wp), (1 - 0.287 * std::log(3.3)) * 3.3, 1e-14);
  EXPECT_GT(j.density(wp), j.density(0.99 * wp));
  EXPECT_GT(j.density(wp), j.density(1.01 * wp));
  // gamma = 1 is Pierson–Moskowitz itself.
  const JonswapSpectrum pm = pierson_moskowitz(0.08, 1.2);
  EXPECT_DOUBLE_EQ(pm.density(1.3 * wp), pm.pm_density(1.3 * wp));
  EXPECT_EQ(j.density(0.0), 0.0);
  EXPECT_EQ(j.density(-1.0), 0.0);
}

TEST(WaveSpectrum, DiscretisedM0GivesHsWithinOnePercent) {
  // 4 sqrt(m0) of the components vs Hs. The default band [0.5, 3] f_p holds 0.99235 Hs^2/16
  // of the JONSWAP(3.3) spectrum and 0.98469 Hs^2/16 of PM (band quadrature, checked below),
  // so the cut-off alone makes 4 sqrt(m0) 0.38 % (0.77 %) low; the random frequencies inside the
  // bins add a Riemann-sum scatter.
  const double Hs = 0.08, Tp = 1.2;
  for (double gamma : {3.3, 1.0}) {
    const JonswapSpectrum s{Hs, Tp, gamma};
    const double f0 = kDefaultFMinOverFp / Tp, f1 = kDefaultFMaxOverFp / Tp;
    const double band = band_integral(s, f0, f1);
    EXPECT_NEAR(band / (Hs * Hs / 16), gamma == 1.0 ? 0.98469 : 0.99235, 1e-4);
    for (std::uint64_t seed : {1u, 2u, 77u}) {
      const auto c = discretise(s, {f0, f1, 256, seed});
      const double m0 = zeroth_moment(c);
      std::printf("[ info ] gamma %.1f seed %2d: 4 sqrt(m0) / Hs = %.5f, m0 / band = %.5f\n",
                  gamma, static_cast<int>(seed), 4 * std::sqrt(m0) / Hs, m0 / band);
      EXPECT_NEAR(4 * std::sqrt(m0) / Hs, 1.0, 0.01);
      EXPECT_NEAR(m0 / band, 1.0, 0.005);  // the Riemann-sum scatter alone
    }
  }
}

TEST(WaveSpectrum, FrequenciesLieInTheirBinsAndPhasesOnZeroToTwoPi) {
  const JonswapSpectrum s{0.08, 1.2, 3.3};
  const auto c = discretise(s, {0.4, 2.5, 64, 5});
  const double dw = 2 * kPi * (2.5 - 0.4) / 64;
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_GE(c[i].omega, 2 * kPi * 0.4 + i * dw - 1e-12);
    EXPECT_LT(c[i].omega, 2 * kPi * 0.4 + (i + 1) * dw + 1e-12);
    EXPECT_GE(c[i].phase, 0.0);
    EXPECT_LT(c[i].phase, 2 * kPi);
    EXPECT_DOUBLE_EQ(c[i].amplitude, std::sqrt(2 * s.density(c[i].omega) * dw));
  }
}

TEST(IrregularWave, SameSeedSameSignalBitForBitOtherSeedsDiffer) {
  IrregularWaveParams p = lab_sea();
  IrregularWave a(p), b(p);
  p.seed = 2;
  IrregularWave c(p);
  double max_diff = 0.0;
  for (double t = 0.0; t < 60.0; t += 0.37) {
    EXPECT_EQ(a.eta(0.3, t), b.eta(0.3, t));  // bit for bit
    EXPECT_EQ(a.u(0.3, -0.2, t), b.u(0.3, -0.2, t));
    max_diff = std::max(max_diff, std::abs(a.eta(0.3, t) - c.eta(0.3, t)));
  }
  EXPECT_GT(max_diff, 0.5 * 0.08);  // two independent records differ by O(Hs)
}

// In-place iterative radix-2 FFT (size a power of two), X_k = sum x_n e^{-2 pi i k n / N}.
void fft(std::vector<std::complex<double>>& x) {
  const std::size_t n = x.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[i], x[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::complex<double> wl = std::polar(1.0, -2 * kPi / static_cast<double>(len));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0);
      for (std::size_t k = 0; k < len / 2; ++k, w *= wl) {
        const auto a = x[i + k], b = x[i + k + len / 2] * w;
        x[i + k] = a + b;
        x[i + k + len / 2] = a - b;
      }
    }
  }
}

TEST(IrregularWave, LongRecordRecoversHsAndTp) {
  // 2^16 samples at dt = 0.11 s: 7209 s (2.0 h, ~6000 peak periods), Nyquist 4.5 Hz > f_max.
  const IrregularWave wave(lab_sea());
  const std::size_t n = 1u << 16;
  const double dt = 0.11;
  std::vector<std::complex<double>> x(n);
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = wave.eta(0.0, i * dt);
    x[i] = e;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n;
  const double hs_record = 4.0 * std::sqrt(sum2 / n - mean * mean);
  // Reference: Hs = 0.08 m; 4 sqrt(m0) of the components is ~0.4 % lower (band cut-off).
  EXPECT_NEAR(hs_record / 0.08, 1.0, 0.03);

  // Periodogram |X_k|^2, smoothed with a box of +-0.02 f_p (+-120 bins of 1/7209 Hz), peak.
  fft(x);
  const double df = 1.0 / (n * dt);
  const std::size_t half = static_cast<std::size_t>(0.02 / 1.2 / df);
  std::vector<double> power(n / 2);
  for (std::size_t k = 0; k < n / 2; ++k) power[k] = std::norm(x[k]);
  double best = 0.0;
  std::size_t k_peak = 0;
  for (std::size_t k = half; k + half < n / 2; ++k) {
    double band = 0.0;
    for (std::size_t m = k - half; m <= k + half; ++m) band += power[m];
    if (band > best) {
      best = band;
      k_peak = k;
    }
  }
  const double tp_record = 1.0 / (k_peak * df);
  std::printf("[ info ] 2 h record: Hs = 4 std(eta) = %.5f m (Hs 0.08, components %.5f), "
              "Tp from smoothed periodogram = %.4f s (Tp 1.2)\n",
              hs_record, wave.discretised_Hs(), tp_record);
  EXPECT_NEAR(tp_record / 1.2, 1.0, 0.03);
}

TEST(IrregularWave, ContinuityHoldsToTheOrderOfTheStretching) {
  // du/dx + dw/dz by central differences below z = 0, relative to max |dw/dz|. Unstretched
  // linear kinematics are divergence-free; Wheeler stretching leaves a residual of relative
  // order eta/d and k a (header comment), so the residual must shrink in proportion to Hs.
  auto residual = [](double Hs) {
    IrregularWaveParams p = lab_sea();
    p.Hs = Hs;
    const IrregularWave w(p);
    const double h = 1e-5;
    double worst = 0.0, scale = 0.0;
    for (double z : {-0.35, -0.2, -0.1, -0.05}) {
      for (double x : {0.0, 0.7, 1.9}) {
        for (double t : {3.0, 11.3, 40.1}) {
          const double dudx = (w.u(x + h, z, t) - w.u(x - h, z, t)) / (2 * h);
          const double dwdz = (w.w(x, z + h, t) - w.w(x, z - h, t)) / (2 * h);
          worst = std::max(worst, std::abs(dudx + dwdz));
          scale = std::max(scale, std::abs(dwdz));
        }
      }
    }
    return worst / scale;
  };
  const double big = residual(0.08), small = residual(0.008);
  std::printf("[ info ] continuity residual / max|dw/dz|: Hs 0.08 -> %.2e, Hs 0.008 -> %.2e\n",
              big, small);
  EXPECT_LT(big, 0.2);
  EXPECT_LT(small, 0.02);
  EXPECT_NEAR(big / small, 10.0, 3.0);  // first order in Hs
  // And with a tiny sea the field is divergence-free to finite-difference accuracy.
  EXPECT_LT(residual(1e-6), 1e-5);
}

TEST(IrregularWave, NoFlowThroughTheBed) {
  for (const auto& p : {lab_sea(), deep_sea(), shallow_swell()}) {
    const IrregularWave wave(p);
    for (double t : {0.0, 5.5, 17.0}) EXPECT_NEAR(wave.w(0.4, -p.depth, t), 0.0, 1e-15);
  }
}

TEST(IrregularWave, StretchingPutsTheMeanLevelValuesAtTheSurface) {
  // Wheeler: z~(eta) = d, so u(eta) = s sum a omega coth(kd) cos(theta) and
  // w(eta) = sum a omega sin(theta), the linear values at z = 0.
  for (int dir : {1, -1}) {
    IrregularWaveParams p = lab_sea();
    p.direction = dir;
    const IrregularWave wave(p);
    const auto& c = wave.components();
    const auto& k = wave.wavenumbers();
    for (double t : {2.0, 9.7}) {
      const double x = 0.6;
      double u0 = 0.0, w0 = 0.0;
      for (std::size_t i = 0; i < c.size(); ++i) {
        const double th = dir * k[i] * x - c[i].omega * t + c[i].phase;
        u0 += dir * c[i].amplitude * c[i].omega / std::tanh(k[i] * 0.4) * std::cos(th);
        w0 += c[i].amplitude * c[i].omega * std::sin(th);
      }
      const double eta = wave.eta(x, t);
      EXPECT_NEAR(wave.u(x, eta, t), u0, 1e-13);
      EXPECT_NEAR(wave.w(x, eta, t), w0, 1e-13);
    }
  }
}

/// u_profile against the generic loop over u() (WaveSource::u_profile) on each line of levels;
/// returns the largest difference [m/s].
double check_profile(const IrregularWave& wave, const std::vector<std::vector<double>>& lines) {
  double worst = 0.0;
  for (const auto& line : lines) {
    const std::vector<double>* z = &line;
    for (double t : {0.0, 3.1, 7.7, 31.4}) {
      for (double x : {0.0, 0.35}) {
        std::vector<double> fast(z->size()), reference(z->size());
        const auto above_fast = wave.u_profile(x, *z, t, fast);
        const auto above_ref = wave.WaveSource::u_profile(x, *z, t, reference);  // loop over u()
        EXPECT_EQ(above_fast, above_ref);
        for (std::size_t i = 0; i < z->size(); ++i) {
          EXPECT_NEAR(fast[i], reference[i], 1e-14) << "z = " << (*z)[i] << " t = " << t
                                                    << " d = " << wave.depth();
          worst = std::max(worst, std::abs(fast[i] - reference[i]));
        }
      }
    }
  }
  return worst;
}

TEST(IrregularWave, ProfileMatchesPointwiseVelocitiesAndClampsAboveTheSurface) {
  for (const auto& p : {lab_sea(), deep_sea(), shallow_swell()}) {
    const double d = p.depth;
    const IrregularWave wave(p);
    std::vector<double> up;  // uniform, ascending, reaching above every crest
    for (double zi = -0.99 * d; zi < 0.25; zi += d / 40) up.push_back(zi);
    std::vector<double> down(up.rbegin(), up.rend());
    std::vector<double> shuffled = up;
    std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937_64(3));
    std::vector<double> uneven;  // non-uniform spacing, duplicates
    for (int i = 0; i < 40; ++i) uneven.push_back(-d + (d + 0.2) * std::pow(i / 39.0, 1.7));
    uneven.push_back(-0.1);
    uneven.push_back(-0.1);
    const double worst = check_profile(wave, {up, down, shuffled, uneven});
    std::printf("[ info ] d = %.1f m, Tp = %.1f s: max |u_profile - u| = %.1e m/s\n", d, p.Tp,
                worst);
  }
  const IrregularWave wave(lab_sea());
  std::vector<double> up;
  for (double zi = -0.395; zi < 0.25; zi += 0.01) up.push_back(zi);
  std::vector<double> out(up.size());
  EXPECT_GT(wave.u_profile(0.0, up, 0.0, out), 0u);
  EXPECT_EQ(out.back(), out[out.size() - 2]);  // both above the surface: the surface value
}

TEST(IrregularWave, QueriesOutsideTheWaterColumnThrow) {
  const IrregularWave wave(lab_sea());
  const double eta = wave.eta(0.2, 4.0);
  EXPECT_THROW(wave.u(0.2, eta + 1e-3, 4.0), std::domain_error);
  EXPECT_THROW(wave.w(0.2, eta + 1e-3, 4.0), std::domain_error);
  EXPECT_THROW(wave.u(0.2, -0.401, 4.0), std::domain_error);
  EXPECT_NO_THROW(wave.u(0.2, eta, 4.0));
  EXPECT_NO_THROW(wave.w(0.2, -0.4, 4.0));
  std::vector<double> z{-0.2, -0.41}, out(2);
  EXPECT_THROW(wave.u_profile(0.2, z, 4.0, out), std::domain_error);
}

TEST(IrregularWave, RampStartsFromRestAndDirectionMirrors) {
  IrregularWaveParams p = lab_sea();
  p.ramp_time = 5.0;
  const IrregularWave ramped(p), full(lab_sea());
  EXPECT_EQ(ramped.eta(0.3, 0.0), 0.0);
  EXPECT_EQ(ramped.u(0.3, -0.2, 0.0), 0.0);
  EXPECT_TRUE(ramped.ramping(4.9));
  EXPECT_FALSE(ramped.ramping(5.0));
  EXPECT_EQ(ramped.eta(0.3, 6.0), full.eta(0.3, 6.0));
  EXPECT_NEAR(ramped.eta(0.3, 2.5), 0.5 * full.eta(0.3, 2.5), 1e-15);  // r(T_r/2) = 1/2
  // s = -1 mirrors the field in x: eta_-(x) = eta_+(-x), u_-(x) = -u_+(-x), w_-(x) = w_+(-x).
  p = lab_sea();
  p.direction = -1;
  const IrregularWave back(p);
  for (double t : {1.0, 8.0}) {
    EXPECT_NEAR(back.eta(0.7, t), full.eta(-0.7, t), 1e-14);
    EXPECT_NEAR(back.u(0.7, -0.25, t), -full.u(-0.7, -0.25, t), 1e-14);
    EXPECT_NEAR(back.w(0.7, -0.25, t), full.w(-0.7, -0.25, t), 1e-14);
  }
}

TEST(IrregularWave, ProfileTiming) {
  // Not asserted: printed for the record. 64 levels over the column and above it, N = 256; the
  // best of 10 batches of 200 calls (the machine is shared: the minimum is the cost, the rest is
  // other load).
  const IrregularWave wave(lab_sea());
  std::vector<double> z(64), out(64);
  for (int i = 0; i < 64; ++i) z[i] = -0.4 + 0.55 * i / 63.0;
  std::vector<double> uneven(64);
  for (int i = 0; i < 64; ++i) uneven[i] = -0.4 + 0.55 * std::pow(i / 63.0, 1.5);
  for (const auto* levels : {&z, &uneven}) {
    double best = 1e300, sink = 0.0;
    for (int batch = 0; batch < 10; ++batch) {
      const int calls = 200;
      const auto t0 = std::chrono::steady_clock::now();
      for (int c = 0; c < calls; ++c) {
        wave.u_profile(0.1 * (c % 7), *levels, 0.01 * c + batch, out);
        sink += out[10];
      }
      const double us = std::chrono::duration<double, std::micro>(
                            std::chrono::steady_clock::now() - t0).count() / calls;
      best = std::min(best, us);
    }
    std::printf("[ info ] u_profile, 64 %s levels, N = 256: %.1f us per call (%g)\n",
                levels == &z ? "uniform" : "non-uniform", best, sink * 0.0);
  }
}

// --- spec ---

WaveSourcePtr build(const nlohmann::json& spec, double depth = 0.4) {
  const JsonFields f(spec, "source");
  return make_irregular(f, depth, 9.81);
}

std::string message(const nlohmann::json& spec) {
  try {
    build(spec);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(IrregularWaveSpec, BuildsWithDefaultsAndDescribesItself) {
  const auto s = build({{"kind", "irregular"}, {"Hs", 0.08}, {"Tp", 1.2}});
  const auto d = s->describe();
  EXPECT_EQ(d["kind"], "irregular");
  EXPECT_EQ(d["spectrum"], "jonswap");
  EXPECT_EQ(d["gamma"].get<double>(), 3.3);
  EXPECT_EQ(d["components"].get<int>(), 256);
  EXPECT_EQ(d["seed"].get<int>(), 1);
  EXPECT_NEAR(d["f_min"].get<double>(), 0.5 / 1.2, 1e-15);
  EXPECT_NEAR(d["f_max"].get<double>(), 3.0 / 1.2, 1e-15);
  EXPECT_NEAR(d["Hs_m0"].get<double>() / 0.08, 1.0, 0.01);
  EXPECT_FALSE(s->ramping(0.0));
  // Same spec as the struct: same signal.
  EXPECT_EQ(s->eta(0.2, 3.0), IrregularWave(lab_sea()).eta(0.2, 3.0));

  const auto pm = build({{"kind", "irregular"}, {"spectrum", "pm"}, {"Hs", 0.08}, {"Tp", 1.2},
                         {"components", 64}, {"seed", 9}, {"f_min", 0.3}, {"f_max", 2.0},
                         {"direction", -1}, {"ramp_time", 3}, {"depth", 0.4}, {"gamma", 1}});
  const auto dp = pm->describe();
  EXPECT_EQ(dp["spectrum"], "pm");
  EXPECT_EQ(dp["gamma"].get<double>(), 1.0);
  EXPECT_EQ(dp["components"].get<int>(), 64);
  EXPECT_EQ(dp["f_max"].get<double>(), 2.0);
  EXPECT_EQ(dp["direction"].get<int>(), -1);
  EXPECT_TRUE(pm->ramping(1.0));
}

TEST(IrregularWaveSpec, ErrorsNameTheKey) {
  const nlohmann::json ok = {{"kind", "irregular"}, {"Hs", 0.08}, {"Tp", 1.2}};
  auto with = [&](const char* key, const nlohmann::json& v) {
    nlohmann::json s = ok;
    s[key] = v;
    return message(s);
  };
  EXPECT_EQ(message(ok), "no error");
  EXPECT_THAT(with("Hz", 1), HasSubstr("source.Hz: unknown key"));
  EXPECT_THAT(with("Hs", -0.1), HasSubstr("source.Hs: must be positive"));
  EXPECT_THAT(with("Hs", 0.32), HasSubstr("source.Hs"));
  EXPECT_THAT(with("Hs", 0.32), HasSubstr("0.78"));
  EXPECT_THAT(with("Tp", 0), HasSubstr("source.Tp: must be positive"));
  EXPECT_THAT(message({{"kind", "irregular"}, {"Hs", 0.08}}), HasSubstr("source.Tp: missing"));
  EXPECT_THAT(with("Tp", 1e6), HasSubstr("source.Tp: gives kd"));
  EXPECT_THAT(with("spectrum", "bretschneider"), HasSubstr("source.spectrum: unknown spectrum"));
  EXPECT_THAT(with("gamma", 0.5), HasSubstr("source.gamma"));
  EXPECT_THAT(with("gamma", 20), HasSubstr("source.gamma"));
  nlohmann::json pm = ok;
  pm["spectrum"] = "pm";
  pm["gamma"] = 3.3;
  EXPECT_THAT(message(pm), HasSubstr("source.gamma: must be absent or 1"));
  EXPECT_THAT(with("components", 8), HasSubstr("source.components: must be between 16 and 4096"));
  EXPECT_THAT(with("components", 5000), HasSubstr("source.components"));
  EXPECT_THAT(with("components", 64.5), HasSubstr("source.components: expected a non-negative"));
  EXPECT_THAT(with("seed", -1), HasSubstr("source.seed"));
  EXPECT_THAT(with("f_min", 0.0), HasSubstr("source.f_min: must be positive"));
  EXPECT_THAT(with("f_min", 3.0), HasSubstr("source.f_min: = 3 Hz must be below f_max = 2.5 Hz"));
  EXPECT_THAT(with("f_min", 0.9), HasSubstr("source.f_min"));  // above f_p = 0.833 Hz
  EXPECT_THAT(with("f_max", 0.8), HasSubstr("source.f_max"));  // below f_p
  EXPECT_THAT(with("direction", 0), HasSubstr("source.direction"));
  EXPECT_THAT(with("ramp_time", -1), HasSubstr("source.ramp_time"));
  EXPECT_THAT(with("depth", 0.5), HasSubstr("source.depth"));
  EXPECT_THAT(with("Hs", "big"), HasSubstr("source.Hs: expected a number"));
}

}  // namespace
}  // namespace wavebroker::waves
