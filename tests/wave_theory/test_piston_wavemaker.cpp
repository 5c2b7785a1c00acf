// Piston wavemaker signals (wave_theory/piston_wavemaker.hpp): the Biesel transfer function
// against the stroke DualSPHysics logs and its shallow/deep limits, Madsen's second-order term in
// deep water, the velocity against the displacement's derivative (ramp included), and a measured
// paddle file.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "wave_theory/dispersion.hpp"
#include "wave_theory/piston_wavemaker.hpp"

namespace wavebroker::waves {
namespace {

// The paper's wave: d = 0.4 m, T = 1.2 s, H = 0.1 m.
RegularPistonSpec papers_wave(int order, double ramp_periods = 2) {
  RegularPistonSpec s;
  s.H = 0.1;
  s.T = 1.2;
  s.depth = 0.4;
  s.order = order;
  s.ramp_periods = ramp_periods;
  return s;
}

TEST(PistonWavemaker, StrokeOfThePapersWaveMatchesDualSPHysics) {
  // d = 0.4 m, T = 1.2 s, H = 0.1 m: DualSPHysics logs "Stroke 0.0806616" (the note, section 4).
  const PistonSignal p = PistonSignal::regular(papers_wave(1));
  EXPECT_NEAR(p.stroke(), 0.0806616, 2e-6);
  EXPECT_EQ(p.second_order(), 0.0);
}

TEST(PistonWavemaker, TransferFunctionLimits) {
  // Shallow water: H/S -> kd (the water column moves as the paddle); deep water: H/S -> 2.
  EXPECT_NEAR(piston_height_to_stroke(0.001, 1.0) / 0.001, 1.0, 1e-5);
  EXPECT_NEAR(piston_height_to_stroke(20.0, 1.0), 2.0, 1e-12);
  // Deep water: 3 cosh kd / sinh^3 kd -> 0 and 2/m1 -> 1, so X2 -> -H^2 / (32 d).
  EXPECT_NEAR(piston_second_order_amplitude(0.1, 20.0, 1.0), -0.01 / 32.0, 1e-12);
}

TEST(PistonWavemaker, VelocityIsTheDerivativeOfTheDisplacement) {
  const RegularPistonSpec s = papers_wave(2, 2);
  const PistonSignal p = PistonSignal::regular(s);
  // kd = 1.2980: 3 cosh kd / sinh^3 kd = 1.21323 < 2 / m1 = 1.61323, so X2 = -0.400 H^2 / (32 d)
  // = -3.12498e-4 m (evaluated separately with scipy's root finder for k).
  EXPECT_NEAR(p.second_order(), -3.12498e-4, 1e-9);
  EXPECT_EQ(p.displacement(0.0), 0.0);
  const double e = 1e-5;
  double worst = 0.0;
  for (double t = 0.013; t < 5.0; t += 0.0731) {  // through the ramp (2.4 s) and after it
    const double fd = (p.displacement(t + e) - p.displacement(t - e)) / (2.0 * e);
    worst = std::max(worst, std::abs(fd - p.velocity(t)));
  }
  EXPECT_LT(worst, 1e-8);
  // After the ramp: the first harmonic's amplitude is S/2.
  const double w = 2.0 * std::numbers::pi / s.T;
  double a1 = 0.0;
  const int n = 1200;
  for (int i = 0; i < n; ++i) {
    const double t = 3.6 + s.T * i / n;
    a1 += 2.0 / n * p.displacement(t) * std::sin(w * t);
  }
  EXPECT_NEAR(a1, 0.5 * p.stroke(), 1e-9);
}

TEST(PistonWavemaker, FromSamplesMeetsTheSamplesAndHasASmoothVelocity) {
  TimeSeries s;
  s.t = {0.0, 0.1, 0.2, 0.3};
  s.v = {0.0, 0.01, 0.03, 0.03};
  s.origin = "test";
  const PistonSignal p = PistonSignal::from_series(s);
  for (std::size_t i = 0; i < s.t.size(); ++i) EXPECT_DOUBLE_EQ(p.displacement(s.t[i]), s.v[i]);
  EXPECT_DOUBLE_EQ(p.displacement(0.15), 0.02);
  EXPECT_DOUBLE_EQ(p.displacement(9.0), 0.03);  // held at the end
  EXPECT_DOUBLE_EQ(p.velocity(0.1), 0.15);      // central difference (0.03 - 0) / 0.2
  EXPECT_DOUBLE_EQ(p.velocity(0.15), 0.5 * (0.15 + 0.1));  // 0.1 = (0.03 - 0.01) / 0.2 at t = 0.2
  EXPECT_DOUBLE_EQ(p.velocity(9.0), 0.0);
  EXPECT_NEAR(p.stroke(), 0.03, 1e-15);
  TimeSeries one;
  one.t = {0.0};
  one.v = {0.0};
  EXPECT_THROW(PistonSignal::from_series(one), InputError);
}

TEST(PistonWavemaker, RefusesBadSpecs) {
  RegularPistonSpec s = papers_wave(3);
  EXPECT_THROW(PistonSignal::regular(s), InputError);
  s.order = 1;
  s.T = -1.0;
  EXPECT_THROW(PistonSignal::regular(s), InputError);
}

}  // namespace
}  // namespace wavebroker::waves
