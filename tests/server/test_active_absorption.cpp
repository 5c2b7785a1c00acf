// Active absorption (paper eqs. 15-16) on synthetic gauge data: signs, magnitudes, filter, start,
// missing readings, per-boundary switches, the delay of the error signal.

#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "server/active_absorption.hpp"
#include "wave_sources/linear_wave.hpp"

namespace wavebroker::server {
namespace {

constexpr double kG = 9.81, kD = 0.4;
const double kC = std::sqrt(kG / kD);  // sqrt(g/d) [1/s]
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

protocol::AbsorptionSettings from_start() {
  protocol::AbsorptionSettings s;
  s.start_time = 0.0;
  return s;
}

struct Lines {
  std::vector<double> u_in = {0.1, 0.2, 0.3}, u_out = {-0.1, 0.0};
};

TEST(ActiveAbsorption, InletMeasuredAboveTargetLowersUInByEq15) {
  ActiveAbsorption a(from_start(), kG, kD);
  Lines l;
  // eta_WG,in - eta_AWAS,in = +0.01 m; outlet gauge on target.
  const auto c = a.correct(0.0, 0.01, std::vector{0.06, 0.02}, std::vector{0.05, 0.02}, false,
                           l.u_in, l.u_out);
  EXPECT_TRUE(c.applied);
  EXPECT_NEAR(c.du_in, -0.01 * kC, 1e-15);
  EXPECT_NEAR(l.u_in[0], 0.1 - 0.01 * kC, 1e-15);
  EXPECT_NEAR(l.u_in[2], 0.3 - 0.01 * kC, 1e-15);  // uniform over depth
  EXPECT_EQ(c.du_out, 0.0);
  EXPECT_EQ(l.u_out, (std::vector{-0.1, 0.0}));
  EXPECT_NEAR(a.gain(), 4.95227, 1e-5);
}

// The piston gain omega (sinh 2kd + 2kd) / (4 sinh^2 kd) against independent figures: Biesel's
// piston transfer H/S = 2 (cosh 2kd - 1) / (sinh 2kd + 2kd) (Dean & Dalrymple eq. 6.21) gives
// U / a = omega / (H/S); its shallow limit is eq. 15's sqrt(g/d), its deep limit omega / 2.
TEST(ActiveAbsorption, PistonGainMatchesLinearPistonTheoryAndItsLimits) {
  const double omega = 2.0 * std::acos(-1.0) / 1.2;
  // kd = 1.2980 for T = 1.2 s, d = 0.4 m (linear dispersion, computed separately).
  const double kd = 1.2980124358624179;
  const double biesel = 2.0 * (std::cosh(2.0 * kd) - 1.0) / (std::sinh(2.0 * kd) + 2.0 * kd);
  EXPECT_NEAR(piston_absorption_gain(omega, kD, kG), omega / biesel, 1e-9);
  EXPECT_NEAR(piston_absorption_gain(omega, kD, kG), 4.22343, 1e-5);
  // T = 200 s in 0.4 m: kd = 0.006; the gain is sqrt(g/d) to O((kd)^2).
  EXPECT_NEAR(piston_absorption_gain(2.0 * std::acos(-1.0) / 200.0, kD, kG) / kC, 1.0, 1e-4);
  // T = 0.5 s in 40 m: kd = 640.
  const double w_deep = 2.0 * std::acos(-1.0) / 0.5;
  EXPECT_NEAR(piston_absorption_gain(w_deep, 40.0, kG), 0.5 * w_deep, 1e-9);
}

TEST(ActiveAbsorption, GainIsShallowWaterPistonOrGiven) {
  protocol::AbsorptionSettings s = from_start();
  s.gain = protocol::AbsorptionGain::piston;
  ActiveAbsorption piston(s, kG, kD, +1, 1.2);
  EXPECT_NEAR(piston.gain(), 4.22343, 1e-5);
  EXPECT_FALSE(piston.gain_without_period());
  Lines l;
  const auto c = piston.correct(0.0, 0.01, std::vector{0.06, 0.02}, std::vector{0.05, 0.03},
                                false, l.u_in, l.u_out);
  EXPECT_NEAR(c.du_in, -0.01 * 4.22343, 1e-6);   // eq. 15 with G
  EXPECT_NEAR(c.du_out, -0.01 * 4.22343, 1e-6);  // eq. 16 with G
  ActiveAbsorption no_period(s, kG, kD, +1, 0.0);
  EXPECT_TRUE(no_period.gain_without_period());
  EXPECT_NEAR(no_period.gain(), kC, 1e-15);
  s.gain = protocol::AbsorptionGain::given;
  s.gain_value = 3.5;
  EXPECT_EQ(ActiveAbsorption(s, kG, kD, +1, 1.2).gain(), 3.5);
}

// The "linear" gain against the project's Airy source (a separate implementation of the same
// theory): an error wave of amplitude a = eta_WG - eta_AWAS under its crest moves each level with
// u(z) = a omega cosh k(z + d) / sinh kd, so the correction at each level must be that u (outlet)
// or minus it (inlet, eq. 15's sign).
TEST(ActiveAbsorption, LinearGainMovesEachLevelAsTheLinearWave) {
  protocol::AbsorptionSettings s = from_start();
  s.gain = protocol::AbsorptionGain::linear;
  const std::vector<double> z = {-0.39, -0.3, -0.2, -0.1, -0.01, 0.0};
  const std::vector<double> z_above = {-0.4, 0.0, 0.03};  // a level above still water
  ActiveAbsorption a(s, kG, kD, +1, 1.2, {0.0, 0.0}, z_above, z);
  EXPECT_FALSE(a.gain_without_period());
  const double amp = 0.01;
  waves::LinearWave airy({.H = 2.0 * amp, .T = 1.2, .depth = kD, .g = kG});  // crest at x = t = 0
  std::vector<double> u_in(z_above.size(), 0.0), u_out(z.size(), 0.0);
  const auto c = a.correct(0.0, 0.01, std::vector{0.05 + amp, 0.02 + amp}, std::vector{0.05, 0.02},
                           false, u_in, u_out);
  ASSERT_TRUE(c.applied);
  for (std::size_t j = 0; j < z.size(); ++j) {
    EXPECT_NEAR(u_out[j], airy.u(0.0, z[j], 0.0), 1e-12) << "level z = " << z[j];
  }
  EXPECT_NEAR(u_in[0], -airy.u(0.0, -0.4, 0.0), 1e-12);  // the bed
  EXPECT_NEAR(u_in[1], -airy.u(0.0, 0.0, 0.0), 1e-12);
  EXPECT_EQ(u_in[2], u_in[1]);  // above still water: z = 0's factor
  // Figures for the paper's flume (linear kd = 1.2980): G = omega / tanh kd = 6.079 1/s at still
  // water, omega / sinh kd = 3.084 1/s at the bed, and gain() the depth mean omega / kd.
  const double omega = 2.0 * std::acos(-1.0) / 1.2, kd = 1.2980124358624179;
  EXPECT_NEAR(a.gain_at(1, 5), omega / std::tanh(kd), 1e-9);
  EXPECT_NEAR(a.gain_at(0, 0), omega / std::sinh(kd), 1e-9);
  EXPECT_NEAR(a.gain(), omega / kd, 1e-9);
  EXPECT_NEAR(c.du_out, amp * omega / kd, 1e-12);  // the recorded du: the depth mean
  // The depth mean of G(z) (trapezoid over 4001 levels) is gain().
  double sum = 0.0;
  const int n = 4000;
  for (int j = 0; j <= n; ++j) {
    const double g = linear_absorption_gain(omega, kD, kG, -kD + kD * j / n);
    sum += (j == 0 || j == n) ? 0.5 * g : g;
  }
  EXPECT_NEAR(sum / n, a.gain(), 1e-6);
}

TEST(ActiveAbsorption, LinearGainInDeepWaterAndWithoutAPeriod) {
  // T = 0.5 s in 40 m (kd = 644): G = omega e^{kz}, finite where cosh and sinh would overflow.
  const double w = 2.0 * std::acos(-1.0) / 0.5, k = w * w / kG;
  EXPECT_NEAR(linear_absorption_gain(w, 40.0, kG, -0.2), w * std::exp(-0.2 * k), 1e-9);
  EXPECT_NEAR(linear_absorption_gain(w, 40.0, kG, -40.0), 0.0, 1e-12);
  // Without the source's period: sqrt(g/d) at every level, and the warning's flag.
  protocol::AbsorptionSettings s = from_start();
  s.gain = protocol::AbsorptionGain::linear;
  const std::vector<double> z = {-0.3, -0.1};
  ActiveAbsorption a(s, kG, kD, +1, 0.0, {0.0, 0.0}, z, z);
  EXPECT_TRUE(a.gain_without_period());
  std::vector<double> u_in(2, 0.0), u_out(2, 0.0);
  a.correct(0.0, 0.01, std::vector{0.06, 0.03}, std::vector{0.05, 0.02}, false, u_in, u_out);
  EXPECT_NEAR(u_out[0], 0.01 * kC, 1e-15);
  EXPECT_NEAR(u_out[1], 0.01 * kC, 1e-15);
  EXPECT_NEAR(u_in[0], -0.01 * kC, 1e-15);
}

TEST(ActiveAbsorption, OutletMeasuredAboveTargetRaisesUOutByEq16) {
  ActiveAbsorption a(from_start(), kG, kD);
  Lines l;
  // eta_AWAS,out - eta_WG,out = -0.02 m  ->  u_out = u_2 + 0.02 sqrt(g/d)
  const auto c = a.correct(0.0, 0.01, std::vector{0.0, 0.01}, std::vector{0.0, -0.01}, false,
                           l.u_in, l.u_out);
  EXPECT_NEAR(c.du_out, 0.02 * kC, 1e-15);
  EXPECT_NEAR(l.u_out[0], -0.1 + 0.02 * kC, 1e-15);
  EXPECT_EQ(c.du_in, 0.0);
  // Below target: the other way round at both ends.
  const auto d = a.correct(0.01, 0.01, std::vector{-0.01, -0.01}, std::vector{0.0, 0.0}, false,
                           l.u_in, l.u_out);
  EXPECT_NEAR(d.du_in, +0.01 * kC, 1e-15);
  EXPECT_NEAR(d.du_out, -0.01 * kC, 1e-15);
}

TEST(ActiveAbsorption, AFlumeRunningTowardsMinusXFlipsBothSigns) {
  ActiveAbsorption a(from_start(), kG, kD, -1);
  Lines l;
  const auto c = a.correct(0.0, 0.01, std::vector{0.01, 0.01}, std::vector{0.0, 0.0}, false,
                           l.u_in, l.u_out);
  EXPECT_NEAR(c.du_in, +0.01 * kC, 1e-15);
  EXPECT_NEAR(c.du_out, -0.01 * kC, 1e-15);
}

TEST(ActiveAbsorption, NaNReadingSkipsThatBoundaryAndIsCounted) {
  ActiveAbsorption a(from_start(), kG, kD);
  Lines l;
  const Lines before;
  auto c = a.correct(0.0, 0.01, std::vector{kNaN, 0.01}, std::vector{0.0, 0.0}, false, l.u_in,
                     l.u_out);
  EXPECT_TRUE(c.applied);  // the outlet was corrected
  EXPECT_EQ(c.du_in, 0.0);
  EXPECT_EQ(l.u_in, before.u_in);
  EXPECT_NEAR(c.du_out, 0.01 * kC, 1e-15);
  EXPECT_EQ(a.skipped_non_finite(), 1u);

  l = Lines{};
  c = a.correct(0.01, 0.01, std::vector{kNaN, kNaN}, std::vector{0.0, 0.0}, false, l.u_in,
                l.u_out);
  EXPECT_FALSE(c.applied);
  EXPECT_EQ(l.u_in, before.u_in);
  EXPECT_EQ(l.u_out, before.u_out);
  EXPECT_EQ(a.skipped_non_finite(), 3u);
  EXPECT_EQ(a.corrected_steps(), 1u);
}

TEST(ActiveAbsorption, FilterFollowsAFirstOrderStepResponse) {
  auto s = from_start();
  s.filter_time = 0.1;  // tau [s]
  ActiveAbsorption a(s, kG, kD);
  const double dt = 0.01, e = 0.01;
  double du = 0.0;
  for (int n = 1; n <= 30; ++n) {
    Lines l;
    du = a.correct((n - 1) * dt, dt, std::vector{e, 0.0}, std::vector{0.0, 0.0}, false, l.u_in,
                   l.u_out).du_in;
    // e_f(t) = e (1 - exp(-t/tau)) after t = n dt
    EXPECT_NEAR(du, -kC * e * (1.0 - std::exp(-n * dt / s.filter_time)), 1e-14) << n;
    if (n == 10) {
      EXPECT_NEAR(du / (-kC * e), 1.0 - std::exp(-1.0), 1e-12);  // 63 % at t = tau
    }
  }
  // A missing reading keeps the filter where it was.
  Lines l;
  a.correct(0.30, dt, std::vector{kNaN, 0.0}, std::vector{0.0, 0.0}, false, l.u_in, l.u_out);
  const double next = a.correct(0.31, dt, std::vector{e, 0.0}, std::vector{0.0, 0.0}, false,
                                l.u_in, l.u_out).du_in;
  EXPECT_NEAR(next, -kC * e * (1.0 - std::exp(-31 * dt / s.filter_time)), 1e-14);
}

TEST(ActiveAbsorption, NothingBeforeTheStartTime) {
  auto s = from_start();
  s.start_time = 0.5;
  ActiveAbsorption a(s, kG, kD);
  Lines l;
  const Lines before;
  auto c = a.correct(0.49, 0.01, std::vector{0.01, 0.01}, std::vector{0.0, 0.0}, false, l.u_in,
                     l.u_out);
  EXPECT_FALSE(c.applied);
  EXPECT_EQ(l.u_in, before.u_in);
  c = a.correct(0.5, 0.01, std::vector{0.01, 0.01}, std::vector{0.0, 0.0}, true, l.u_in, l.u_out);
  EXPECT_TRUE(c.applied);  // an explicit start time overrides the ramp
}

TEST(ActiveAbsorption, WithoutAStartTimeItWaitsForTheRampToEnd) {
  ActiveAbsorption a(protocol::AbsorptionSettings{}, kG, kD);
  Lines l;
  EXPECT_FALSE(a.correct(0.0, 0.01, std::vector{0.01, 0.01}, std::vector{0.0, 0.0}, true, l.u_in,
                         l.u_out).applied);
  EXPECT_TRUE(a.correct(0.01, 0.01, std::vector{0.01, 0.01}, std::vector{0.0, 0.0}, false,
                        l.u_in, l.u_out).applied);
}

TEST(ActiveAbsorption, EachBoundaryCanBeSwitchedOff) {
  auto s = from_start();
  s.inlet = false;
  ActiveAbsorption a(s, kG, kD);
  Lines l;
  const auto c = a.correct(0.0, 0.01, std::vector{0.01, 0.01}, std::vector{0.0, 0.0}, false,
                           l.u_in, l.u_out);
  EXPECT_EQ(c.du_in, 0.0);
  EXPECT_EQ(l.u_in, Lines{}.u_in);
  EXPECT_NEAR(c.du_out, 0.01 * kC, 1e-15);
  // The outlet-only case needs just the inlet gauge index 1; an inlet-only one only gauge 0.
  auto t = from_start();
  t.outlet = false;
  ActiveAbsorption b(t, kG, kD);
  EXPECT_NEAR(b.correct(0.0, 0.01, std::vector{0.01}, std::vector{0.0}, false, l.u_in, l.u_out)
                  .du_in, -0.01 * kC, 1e-15);
}

}  // namespace
}  // namespace wavebroker::server

namespace wavebroker::server {
namespace {

// Delay (active_absorption.hpp "Delay"): the correction after the request at t uses the error at
// t - D, linearly interpolated between requests; none before the record reaches back.
TEST(ActiveAbsorption, DelayedCorrectionUsesTheErrorDSecondsEarlier) {
  constexpr double kDt = 0.01, kDelay = 0.089;
  const double omega = 2.0 * std::acos(-1.0) / 1.2;
  ActiveAbsorption a(from_start(), kG, kD, +1, 0.0, std::array<double, 2>{kDelay, 0.0});
  EXPECT_EQ(a.delay()[0], kDelay);
  int first = -1;
  double worst = 0.0;
  for (int n = 0; n < 300; ++n) {
    const double t = n * kDt;
    const double e = 0.01 * std::sin(omega * t);
    Lines l;
    const auto c = a.correct(t, kDt, std::vector{e, 0.02}, std::vector{0.0, 0.02 + e}, false,
                             l.u_in, l.u_out);
    EXPECT_NEAR(c.du_out, -e * kC, 1e-15);  // the outlet has no delay
    if (t < kDelay - 1e-12) {
      EXPECT_EQ(c.du_in, 0.0) << t;
      continue;
    }
    if (first < 0) first = n;
    // Linear interpolation over dt: error at most (omega dt)^2 / 8 of the amplitude.
    worst = std::max(worst, std::abs(c.du_in + 0.01 * std::sin(omega * (t - kDelay)) * kC));
  }
  EXPECT_EQ(first, 9);  // t = 0.09 s is the first request with t - D >= 0
  EXPECT_LT(worst, 0.01 * kC * std::pow(omega * kDt, 2) / 8.0 + 1e-15);
  EXPECT_GT(worst, 0.0);  // it does interpolate (0.089 is not a multiple of dt)
}

TEST(ActiveAbsorption, TravelTimeDelaysFromTheGaugeDistancesAndThePhaseSpeed) {
  protocol::AbsorptionSettings s = from_start();
  protocol::Scene scene;
  scene.g = kG;
  scene.depth = kD;
  scene.dt_coupling = 0.01;
  scene.inlet.x = 0.0;
  scene.outlet.x = 4.0;
  scene.gauge_x = {0.16, 3.92};
  bool no_period = true;
  s.delay = {0.05, 0.03};
  auto d = absorption_delays(s, scene, 1.2, no_period);
  EXPECT_FALSE(no_period);
  EXPECT_EQ(d[0], 0.05);  // given delays
  EXPECT_EQ(d[1], 0.03);
  s.delay_travel_time = {false, true};  // the outlet's from the travel time, the inlet's given
  d = absorption_delays(s, scene, 1.2, no_period);
  EXPECT_EQ(d[0], 0.05);
  EXPECT_NEAR(d[1], 0.08 / 1.6135401 - 0.01, 1e-6);
  s.delay_travel_time = {true, true};
  d = absorption_delays(s, scene, 1.2, no_period);
  // T = 1.2 s, d = 0.4 m: kd = 1.29801, c = omega / k = 1.613540 m/s (linear dispersion, solved
  // separately); 0.16 / c - 0.01 and 0.08 / c - 0.01.
  EXPECT_NEAR(d[0], 0.16 / 1.6135401 - 0.01, 1e-6);
  EXPECT_NEAR(d[1], 0.08 / 1.6135401 - 0.01, 1e-6);
  scene.gauge_x = {0.005, 3.995};  // closer than one coupling step's travel: no delay
  d = absorption_delays(s, scene, 1.2, no_period);
  EXPECT_EQ(d[0], 0.0);
  d = absorption_delays(s, scene, 0.0, no_period);  // no period known
  EXPECT_TRUE(no_period);
  EXPECT_EQ(d[1], 0.0);
  s.delay_travel_time = {false, false};
  d = absorption_delays(s, scene, 0.0, no_period);  // given delays need none
  EXPECT_FALSE(no_period);
  EXPECT_EQ(d[0], 0.05);
}

}  // namespace
}  // namespace wavebroker::server
