// Stream-function (Fourier approximation) wave: published reference solutions, the free-surface
// conditions between the collocation points, continuity, the small-height (Airy) limit, the
// fixed-frame conventions shared with LinearWave, and the spec factory's errors.
// Reference values are from /shared/notes/wave_theory.md (sources named at each test).

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "common/json_fields.hpp"
#include "wave_sources/linear_wave.hpp"
#include "wave_sources/stream_function_wave.hpp"

namespace wavebroker::waves {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;

/// The "Ren" case of the note: d = 0.4 m, H = 0.1 m, T = 1.2 s, g = 9.81, zero Eulerian current.
StreamFunctionWaveParams ren_wave(MeanCurrent criterion = MeanCurrent::eulerian) {
  StreamFunctionWaveParams p;
  p.wave.H = 0.1;
  p.wave.T = 1.2;
  p.wave.depth = 0.4;
  p.wave.g = 9.81;
  p.wave.N = 20;
  p.wave.criterion = criterion;
  return p;
}

TEST(StreamFunctionWave, RoenbyFentonWaveCase) {
  // roenby/fentonWave fenton.m case, reproduced to 1e-7 in Raschii tests/test_fenton.py (note,
  // section 1): H = 0.2 m, d = 0.5 m, lambda = 2 m, N = 30, g = 9.81, ubar1 = 0.
  // Measured: c = 1.7990246965 (3.1e-8 above the reference), Q = 0.8737954299 (+1.5e-8),
  // R = 6.5335545276 (+6.3e-8), crest 0.625633214, trough 0.425633214; the same to 1e-11
  // with 5, 14 or 30 height steps, so the 1e-7 tolerance is Raschii's reproduction level.
  FourierWaveInput in;
  in.H = 0.2;
  in.depth = 0.5;
  in.wavelength = 2.0;
  in.N = 30;
  const FourierSolution s = solve_fourier_wave(in);
  EXPECT_NEAR(s.c, 1.799024665755609, 1e-7);
  EXPECT_NEAR(s.Q, 0.873795415021738, 1e-7);
  EXPECT_NEAR(s.R, 6.53355446469293, 1e-7);
  EXPECT_NEAR(s.k_eta_nodes.front() / s.k, 0.6256332, 1e-7);  // crest above the bed [m]
  EXPECT_NEAR(s.k_eta_nodes.back() / s.k, 0.4256332, 1e-7);   // trough above the bed [m]
  EXPECT_NEAR(s.ubar1, 0.0, 1e-12);
  EXPECT_NEAR(s.wavelength, 2.0, 1e-12);
}

TEST(StreamFunctionWave, RenCaseMatchesTheFourierReference) {
  // Note, "Reference values" table, row "same / Fourier N=10-30" (Raschii): L = 1.9901 m,
  // crest +0.0574 / trough -0.0426 m vs MWL, u at the crest surface 0.3797 m/s, u at the bed
  // under the crest 0.1563 m/s. The reference is rounded to 4 decimals: tolerance 6e-5.
  StreamFunctionWave w(ren_wave());
  EXPECT_NEAR(w.wavelength(), 1.9901, 6e-5);
  const double crest = w.eta(0.0, 0.0);
  EXPECT_NEAR(crest, 0.0574, 6e-5);
  EXPECT_NEAR(w.eta(0.5 * w.wavelength(), 0.0), -0.0426, 6e-5);
  EXPECT_NEAR(w.u(0.0, crest, 0.0), 0.3797, 6e-5);
  EXPECT_NEAR(w.u(0.0, -0.4, 0.0), 0.1563, 6e-5);
  EXPECT_NEAR(w.solution().ubar1, 0.0, 1e-12);
  EXPECT_NEAR(*w.period(), 1.2, 1e-12);
  // Note: H/H_max = 0.44 for this case.
  EXPECT_NEAR(w.describe()["H_over_Hmax"].get<double>(), 0.44, 0.005);
}

TEST(StreamFunctionWave, RenCaseWithZeroMassTransport) {
  // Note: Stokes-5 with ubar2 = 0 gives L = 1.9592 m (c = 1.6327 m/s); second-order theory
  // gives a return current q/d = g H^2/(8 c d) = 0.018 m/s, i.e. ubar1 = -0.018 m/s.
  // Fourier and Stokes-5 differ by ~5e-5 relative in L for ubar1 = 0 (1.9901 vs 1.9902), and
  // the reference is rounded to 5 digits: we allow 2e-4 relative. Measured: L = 1.959255 m
  // (2.8e-5 relative), c = 1.632712 m/s, ubar1 = -0.018357 m/s.
  StreamFunctionWave w(ren_wave(MeanCurrent::mass_transport));
  EXPECT_NEAR(w.wavelength() / 1.9592, 1.0, 2e-4);
  EXPECT_NEAR(w.celerity() / 1.6327, 1.0, 2e-4);
  EXPECT_NEAR(w.solution().ubar2, 0.0, 1e-12);
  EXPECT_NEAR(w.solution().ubar1, -0.018, 0.002);
}

TEST(StreamFunctionWave, FentonProgramCaseHalfTheDepthHigh) {
  // Note: H/d = 0.45, lambda/d = 8, Fourier N = 20, Fenton program output (Tsai
  // Solution/Surface/Flowfield(Fourier).res): crest +0.3062 d, trough -0.1438 d,
  // T sqrt(g/d) = 8.2599, c = 0.9685 sqrt(gd), ubar2 = 0.0240 sqrt(gd), R = 1.4752 gd,
  // Q = 0.9445 sqrt(g d^3), u at the crest surface 0.3871 sqrt(gd), at the bed 0.1850 sqrt(gd).
  // The current criterion is ubar1 = 0. Reference rounded to 4 decimals: tolerance 6e-5.
  const double d = 1.0, g = 9.81;
  StreamFunctionWaveParams p;
  p.wave.H = 0.45 * d;
  p.wave.wavelength = 8.0 * d;
  p.wave.depth = d;
  p.wave.g = g;
  StreamFunctionWave w(p);
  const double vel = std::sqrt(g * d);
  const double crest = w.eta(0.0, 0.0);
  EXPECT_NEAR(crest / d, 0.3062, 6e-5);
  EXPECT_NEAR(w.eta(4.0 * d, 0.0) / d, -0.1438, 6e-5);
  EXPECT_NEAR(*w.period() * std::sqrt(g / d), 8.2599, 6e-5);
  EXPECT_NEAR(w.celerity() / vel, 0.9685, 6e-5);
  EXPECT_NEAR(w.solution().ubar2 / vel, 0.0240, 6e-5);
  EXPECT_NEAR(w.solution().R / (g * d), 1.4752, 6e-5);
  EXPECT_NEAR(w.solution().Q / (vel * d), 0.9445, 6e-5);
  EXPECT_NEAR(w.u(0.0, crest, 0.0) / vel, 0.3871, 6e-5);
  EXPECT_NEAR(w.u(0.0, -d, 0.0) / vel, 0.1850, 6e-5);
}

TEST(StreamFunctionWave, ConvergesInTheNumberOfModes) {
  // The Fourier series converges geometrically for this moderate wave (note: "Fourier N=10-30"
  // all give L = 1.9901). Measured: L(N=4) - L(N=30) = 7.8e-6 m, L(N=10) = L(N=30) to 1e-9 m;
  // every solution ends with a residual at round-off (< 1e-14).
  auto solve = [](int N) {
    StreamFunctionWaveParams p = ren_wave();
    p.wave.N = N;
    return solve_fourier_wave(p.wave);
  };
  const FourierSolution s4 = solve(4), s10 = solve(10), s30 = solve(30);
  EXPECT_NEAR(s10.wavelength, s30.wavelength, 1e-8);
  EXPECT_GT(std::abs(s4.wavelength - s30.wavelength), 1e-6);  // N = 4 is visibly truncated
  EXPECT_LT(std::abs(s4.wavelength - s30.wavelength), 2e-5);
  for (const FourierSolution* s : {&s4, &s10, &s30}) EXPECT_LT(s->residual, 1e-13);
}

TEST(StreamFunctionWave, SmallHeightIsTheAiryWave) {
  // H = 1e-4 m in the Ren depth and period: eps = kH/2 = 1.6e-4, so the amplitude dispersion
  // of the wavelength is O(eps^2) ~ 1e-7 relative and the second harmonic of eta is
  // (kH^2/16) coth kd (3 coth^2 kd - 1) ~ 7e-9 m (note, section 3) = 7e-5 H.
  StreamFunctionWaveParams p = ren_wave();
  p.wave.H = 1e-4;
  StreamFunctionWave w(p);
  LinearWaveParams lp;
  lp.H = 1e-4;
  lp.T = 1.2;
  lp.depth = 0.4;
  LinearWave airy(lp);
  EXPECT_NEAR(w.wavelength() / airy.wavelength(), 1.0, 1e-6);
  for (double x = 0.0; x < 2.0; x += 0.1) {
    EXPECT_NEAR(w.eta(x, 0.3), airy.eta(x, 0.3), 2e-4 * lp.H) << "x = " << x;
    const double scale = 0.5 * lp.H * 2 * kPi / 1.2;  // a omega [m/s]
    EXPECT_NEAR(w.u(x, -0.2, 0.3), airy.u(x, -0.2, 0.3), 1e-4 * scale) << "x = " << x;
    EXPECT_NEAR(w.w(x, -0.2, 0.3), airy.w(x, -0.2, 0.3), 1e-4 * scale) << "x = " << x;
  }
}

TEST(StreamFunctionWave, SurfaceConditionsHoldBetweenTheCollocationPoints) {
  // (S4) psi(X, k eta(X)) = -Q and (S5) (U^2+V^2)/2 + k eta = R are imposed only at
  // X_m = m pi/N; midway between them the residual measures the truncation of the series.
  // Measured for the Ren case with N = 20: 3.9e-13 (kinematic, relative to Q) and 3.0e-13
  // (dynamic, relative to R); we require 1e-10.
  StreamFunctionWave w(ren_wave());
  const FourierSolution& s = w.solution();
  const double vel = std::sqrt(s.g / s.k);
  const double Qn = s.Q / (vel / s.k), Rn = s.R * s.k / s.g;  // dimensionless Q, R
  double worst_kinematic = 0.0, worst_dynamic = 0.0;
  for (int m = 0; m < s.N; ++m) {
    const double X = (m + 0.5) * kPi / s.N;
    const double Y = s.k_eta(X);
    worst_kinematic = std::max(worst_kinematic, std::abs(s.psi(X, Y) + Qn) / Qn);
    const double U = s.U(X, Y), V = s.V(X, Y);
    worst_dynamic = std::max(worst_dynamic, std::abs(0.5 * (U * U + V * V) + Y - Rn) / Rn);
  }
  EXPECT_LT(worst_kinematic, 1e-10);
  EXPECT_LT(worst_dynamic, 1e-10);
  RecordProperty("kinematic_residual", std::to_string(worst_kinematic));
  RecordProperty("dynamic_residual", std::to_string(worst_dynamic));
}

TEST(StreamFunctionWave, FixedFrameFieldsSatisfyTheSurfaceConditions) {
  // In the fixed frame, at z = eta: d eta/dt + u d eta/dx = w (kinematic) and, the flow being
  // steady in the frame moving at c, ((u - c)^2 + w^2)/2 + g (eta + d) = R (dynamic).
  // Central differences with h = 1e-5 carry an error ~h^2 eta''' ~ 1e-9 m/s.
  StreamFunctionWave w(ren_wave());
  const FourierSolution& s = w.solution();
  const double h = 1e-5, t = 0.4;
  for (double x = 0.013; x < w.wavelength(); x += 0.097) {
    const double e = w.eta(x, t);
    const double detadt = (w.eta(x, t + h) - w.eta(x, t - h)) / (2 * h);
    const double detadx = (w.eta(x + h, t) - w.eta(x - h, t)) / (2 * h);
    const double u = w.u(x, e, t), v = w.w(x, e, t);
    EXPECT_NEAR(detadt + u * detadx, v, 1e-7) << "x = " << x;
    const double bernoulli = 0.5 * ((u - s.c) * (u - s.c) + v * v) + s.g * (e + s.depth);
    EXPECT_NEAR(bernoulli / s.R, 1.0, 1e-8) << "x = " << x;
  }
}

TEST(StreamFunctionWave, SatisfiesContinuityAndTheBedCondition) {
  // du/dx + dw/dz = 0 by central differences (h = 1e-5 m, error ~h^2 k^3 u ~ 1e-9), relative
  // to the scale a omega k.
  StreamFunctionWave w(ren_wave());
  const double h = 1e-5, t = 0.3;
  const double scale = 0.05 * 2 * kPi / 1.2 * w.wavenumber();
  for (double z : {-0.39, -0.2, -0.1, -0.042}) {  // the trough is at -0.0426
    for (double x : {0.1, 0.7, 1.3}) {
      const double dudx = (w.u(x + h, z, t) - w.u(x - h, z, t)) / (2 * h);
      const double dwdz = (w.w(x, z + h, t) - w.w(x, z - h, t)) / (2 * h);
      EXPECT_NEAR((dudx + dwdz) / scale, 0.0, 1e-6) << "x=" << x << " z=" << z;
    }
  }
  EXPECT_NEAR(w.w(0.3, -0.4, 0.7), 0.0, 1e-15);
}

TEST(StreamFunctionWave, MeanLevelIsStillWaterLevel) {
  // (F7): the surface averages to z = 0 over a wavelength (trapezoid rule is exact for the
  // cosine series sampled at 2N or more points).
  StreamFunctionWave w(ren_wave());
  const int n = 200;
  double mean = 0.0;
  for (int i = 0; i < n; ++i) mean += w.eta(i * w.wavelength() / n, 0.0) / n;
  EXPECT_NEAR(mean, 0.0, 1e-12);
}

TEST(StreamFunctionWave, TravelsAtTheCelerityPhaseAndDirection) {
  StreamFunctionWave w(ren_wave());
  const double c = w.celerity();
  EXPECT_NEAR(c * *w.period(), w.wavelength(), 1e-12);
  for (double tau : {0.1, 0.37, 2.5}) {
    EXPECT_NEAR(w.eta(0.3 + c * tau, 0.2 + tau), w.eta(0.3, 0.2), 1e-13);
  }
  // phase shifts like cos(kx - omega t + phi): with phi = pi/2 the crest is at kx = -pi/2.
  StreamFunctionWaveParams shifted = ren_wave();
  shifted.phase = 0.5 * kPi;
  StreamFunctionWave ws(shifted);
  EXPECT_NEAR(ws.eta(-0.25 * ws.wavelength(), 0.0), w.eta(0.0, 0.0), 1e-13);
  EXPECT_NEAR(ws.eta(0.1, 0.0), w.eta(0.1 + 0.25 * w.wavelength(), 0.0), 1e-13);
  // direction -1 mirrors the wave: eta(-x) equal, u(-x) opposite, w(-x) equal.
  StreamFunctionWaveParams back = ren_wave();
  back.direction = -1;
  StreamFunctionWave wb(back);
  for (double x : {0.1, 0.45, 1.7}) {
    EXPECT_NEAR(wb.eta(-x, 0.3), w.eta(x, 0.3), 1e-14);
    EXPECT_NEAR(wb.u(-x, -0.1, 0.3), -w.u(x, -0.1, 0.3), 1e-14);
    EXPECT_NEAR(wb.w(-x, -0.1, 0.3), w.w(x, -0.1, 0.3), 1e-14);
  }
  EXPECT_NEAR(wb.eta(-0.3 - c * 0.4, 0.2 + 0.4), wb.eta(-0.3, 0.2), 1e-13);
  EXPECT_LT(wb.u(0.0, 0.0, 0.0), 0.0);
}

TEST(StreamFunctionWave, RampStartsFromRestAndReachesFullHeight) {
  StreamFunctionWaveParams p = ren_wave(MeanCurrent::mass_transport);  // ubar1 != 0 is ramped too
  p.ramp_periods = 2;
  StreamFunctionWave w(p);
  StreamFunctionWave full(ren_wave(MeanCurrent::mass_transport));
  EXPECT_EQ(w.eta(0.0, 0.0), 0.0);
  EXPECT_EQ(w.u(0.0, -0.2, 0.0), 0.0);
  EXPECT_EQ(w.u(0.5, -0.2, 0.0), 0.0);
  EXPECT_TRUE(w.ramping(1.0));
  EXPECT_FALSE(w.ramping(2.4));
  EXPECT_DOUBLE_EQ(w.eta(0.0, 2.4 + 1.2 * 3), full.eta(0.0, 2.4 + 1.2 * 3));
  EXPECT_DOUBLE_EQ(w.u(0.2, -0.1, 3.0), full.u(0.2, -0.1, 3.0));
}

TEST(StreamFunctionWave, QueriesOutsideTheWaterColumnThrow) {
  StreamFunctionWave w(ren_wave());
  const double crest = w.eta(0.0, 0.0);
  EXPECT_THROW(w.u(0.0, crest + 0.001, 0.0), std::domain_error);
  EXPECT_THROW(w.w(0.0, -0.41, 0.0), std::domain_error);
  EXPECT_NO_THROW(w.u(0.0, crest, 0.0));
  std::vector<double> z{-0.5, 0.0}, out(2);
  EXPECT_THROW(w.u_profile(0.0, z, 0.0, out), std::domain_error);
}

TEST(StreamFunctionWave, ProfileMatchesPointwiseVelocitiesAndClampsAboveTheSurface) {
  StreamFunctionWave w(ren_wave());
  std::vector<double> z;
  for (double zi = -0.395; zi < 0.2; zi += 0.01) z.push_back(zi);
  for (double t : {0.0, 0.31, 0.77}) {
    std::vector<double> fast(z.size()), reference(z.size());
    const auto above_fast = w.u_profile(0.3, z, t, fast);
    const auto above_ref = w.WaveSource::u_profile(0.3, z, t, reference);
    EXPECT_EQ(above_fast, above_ref);
    EXPECT_GT(above_fast, 0u);
    for (std::size_t i = 0; i < z.size(); ++i) EXPECT_NEAR(fast[i], reference[i], 1e-15) << i;
  }
}

TEST(StreamFunctionWave, DeepWaterAndManyModesStayFinite) {
  // kd ~ 40 with N = 64: cosh(64 kd) would overflow; the exponential form must not.
  StreamFunctionWaveParams p;
  p.wave.H = 0.05;
  p.wave.T = 1.0;
  p.wave.depth = 10.0;
  p.wave.N = 64;
  StreamFunctionWave w(p);
  EXPECT_TRUE(std::isfinite(w.u(0.0, 0.0, 0.0)));
  EXPECT_TRUE(std::isfinite(w.u(0.0, -10.0, 0.0)));
  // Deep-water Stokes (note, section 1, deep-water limits C0 = 1, C2 = 1/2, C4 = 1/8):
  // c sqrt(k/g) = 1 + eps^2/2 + eps^4/8 + O(eps^6), eps = kH/2 = 0.1 here, so ~1e-6 remains.
  const double eps = 0.5 * w.wavenumber() * p.wave.H;
  EXPECT_NEAR(w.celerity() * std::sqrt(w.wavenumber() / 9.81),
              1.0 + eps * eps / 2 + std::pow(eps, 4) / 8, 2e-6);
}

WaveSourcePtr build(const nlohmann::json& spec, double depth = 0.4) {
  JsonFields f(spec, "source");
  return make_streamfunction(f, depth, 9.81);
}

std::string message(const nlohmann::json& spec, double depth = 0.4) {
  try {
    build(spec, depth);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(StreamFunctionFactory, BuildsFromItsSpec) {
  auto s = build({{"kind", "streamfunction"}, {"H", 0.1}, {"T", 1.2}, {"N", 16},
                  {"current", "mass_transport"}, {"phase", 0.3}, {"direction", -1},
                  {"ramp_periods", 2}, {"depth", 0.4}});
  const auto d = s->describe();
  EXPECT_EQ(d["kind"], "streamfunction");
  EXPECT_EQ(d["N"], 16);
  EXPECT_EQ(d["current"], "mass_transport");
  EXPECT_NEAR(d["wavelength"].get<double>(), 1.9592, 2e-3);
  EXPECT_NEAR(d["ubar2"].get<double>(), 0.0, 1e-12);
  for (const char* key : {"H", "T", "depth", "current_value", "kd", "celerity", "ubar1",
                          "H_over_Hmax"}) {
    EXPECT_TRUE(d.contains(key)) << key;
  }
  EXPECT_TRUE(s->ramping(1.0));
}

TEST(StreamFunctionFactory, ErrorsNameTheKey) {
  const nlohmann::json ok = {{"kind", "streamfunction"}, {"H", 0.1}, {"T", 1.2}};
  auto with = [&](const char* key, const nlohmann::json& value) {
    nlohmann::json spec = ok;
    spec[key] = value;
    return spec;
  };
  EXPECT_THAT(message(with("period", 2)), HasSubstr("source.period: unknown key"));
  EXPECT_THAT(message(with("N", 3)), HasSubstr("source.N: must be an integer in 4..64"));
  EXPECT_THAT(message(with("N", 65)), HasSubstr("source.N"));
  EXPECT_THAT(message(with("N", 20.5)), HasSubstr("source.N"));
  EXPECT_THAT(message(with("current", "lagrangian")), HasSubstr("source.current"));
  EXPECT_THAT(message(with("depth", 0.5)), HasSubstr("source.depth"));
  EXPECT_THAT(message(with("direction", 0)), HasSubstr("source.direction"));
  EXPECT_THAT(message(with("H", -0.1)), HasSubstr("source.H: must be positive"));
  EXPECT_THAT(message(with("H", 0.35)), HasSubstr("0.78"));
  EXPECT_THAT(message({{"kind", "streamfunction"}, {"H", 0.1}}), HasSubstr("source.T: missing"));
}

TEST(StreamFunctionFactory, RefusesWavesAboveTheHighestWave) {
  // Deep water, T = 1 s, d = 2 m: lambda ~ 1.56 m (linear), the highest wave (Fenton 1990
  // eq. 32, H/lambda -> 0.1411) is ~0.22-0.26 m; H = 0.3 m is far above it, though
  // H/d = 0.15 < 0.78. It is refused before any Newton iteration (H > 1.2 H_max with the
  // linear wavelength), naming H.
  EXPECT_THAT(message({{"kind", "streamfunction"}, {"H", 0.3}, {"T", 1.0}}, 2.0),
              HasSubstr("source.H: = 0.3 m is far above the highest steady wave (about 0.220498 m"));
  // Ren depth and period: H = 0.22 m (H/H_max = 0.9) is solved, H = 0.26 m is refused.
  EXPECT_EQ(message({{"kind", "streamfunction"}, {"H", 0.22}, {"T", 1.2}}), "no error");
  EXPECT_THAT(message({{"kind", "streamfunction"}, {"H", 0.26}, {"T", 1.2}}),
              HasSubstr("source.H"));
}

}  // namespace
}  // namespace wavebroker::waves
