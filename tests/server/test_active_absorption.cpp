// Active absorption (paper eqs. 15-16) on synthetic gauge data: signs, magnitudes, start after
// the ramp, missing readings.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "server/active_absorption.hpp"

namespace wavebroker::server {
namespace {

constexpr double kG = 9.81, kD = 0.4;
const double kC = std::sqrt(kG / kD);  // sqrt(g/d) [1/s]
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr bool kRamping = true, kRamped = false;

struct Lines {
  std::vector<double> u_in = {0.1, 0.2, 0.3}, u_out = {-0.1, 0.0};
};

TEST(ActiveAbsorption, InletMeasuredAboveTargetLowersUInByEq15) {
  ActiveAbsorption a(kG, kD);
  Lines l;
  // eta_WG,in - eta_AWAS,in = +0.01 m; outlet gauge on target.
  const auto c = a.correct(std::vector{0.06, 0.02}, std::vector{0.05, 0.02}, kRamped, l.u_in, l.u_out);
  EXPECT_TRUE(c.applied);
  EXPECT_NEAR(c.du_in, -0.01 * kC, 1e-15);  // 0.01 is 0.06 - 0.05 only to round-off
  EXPECT_NEAR(l.u_in[0], 0.1 - 0.01 * kC, 1e-15);
  EXPECT_NEAR(l.u_in[2], 0.3 - 0.01 * kC, 1e-15);  // uniform over depth
  EXPECT_EQ(c.du_out, 0.0);
  EXPECT_EQ(l.u_out, (std::vector{-0.1, 0.0}));
  EXPECT_EQ(a.gain(), std::sqrt(kG / kD));
}

TEST(ActiveAbsorption, OutletMeasuredAboveTargetRaisesUOutByEq16) {
  ActiveAbsorption a(kG, kD);
  Lines l;
  // eta_AWAS,out - eta_WG,out = -0.02 m  ->  u_out = u_2 + 0.02 sqrt(g/d)
  const auto c = a.correct(std::vector{0.0, 0.01}, std::vector{0.0, -0.01}, kRamped, l.u_in, l.u_out);
  EXPECT_NEAR(c.du_out, 0.02 * kC, 1e-15);
  EXPECT_NEAR(l.u_out[0], -0.1 + 0.02 * kC, 1e-15);
  EXPECT_EQ(c.du_in, 0.0);
  // Below target: the other way round at both ends.
  const auto d = a.correct(std::vector{-0.01, -0.01}, std::vector{0.0, 0.0}, kRamped, l.u_in, l.u_out);
  EXPECT_EQ(d.du_in, +0.01 * kC);
  EXPECT_EQ(d.du_out, -0.01 * kC);
}

TEST(ActiveAbsorption, AFlumeRunningTowardsMinusXFlipsBothSigns) {
  ActiveAbsorption a(kG, kD, -1);
  Lines l;
  const auto c = a.correct(std::vector{0.01, 0.01}, std::vector{0.0, 0.0}, kRamped, l.u_in, l.u_out);
  EXPECT_EQ(c.du_in, +0.01 * kC);
  EXPECT_EQ(c.du_out, -0.01 * kC);
}

TEST(ActiveAbsorption, NaNReadingSkipsThatBoundaryAndIsCounted) {
  ActiveAbsorption a(kG, kD);
  Lines l;
  const Lines before;
  auto c = a.correct(std::vector{kNaN, 0.01}, std::vector{0.0, 0.0}, kRamped, l.u_in, l.u_out);
  EXPECT_TRUE(c.applied);  // the outlet was corrected
  EXPECT_EQ(c.du_in, 0.0);
  EXPECT_EQ(l.u_in, before.u_in);
  EXPECT_EQ(c.du_out, 0.01 * kC);
  EXPECT_EQ(a.skipped_non_finite(), 1u);

  l = Lines{};
  c = a.correct(std::vector{kNaN, kNaN}, std::vector{0.0, 0.0}, kRamped, l.u_in, l.u_out);
  EXPECT_FALSE(c.applied);
  EXPECT_EQ(l.u_in, before.u_in);
  EXPECT_EQ(l.u_out, before.u_out);
  EXPECT_EQ(a.skipped_non_finite(), 3u);
  EXPECT_EQ(a.corrected_steps(), 1u);
}

TEST(ActiveAbsorption, NothingWhileTheSourceRamps) {
  ActiveAbsorption a(kG, kD);
  Lines l;
  const Lines before;
  const auto c = a.correct(std::vector{0.01, 0.01}, std::vector{0.0, 0.0}, kRamping, l.u_in, l.u_out);
  EXPECT_FALSE(c.applied);
  EXPECT_EQ(l.u_in, before.u_in);
  EXPECT_EQ(l.u_out, before.u_out);
  EXPECT_EQ(a.corrected_steps(), 0u);
  EXPECT_TRUE(a.correct(std::vector{0.01, 0.01}, std::vector{0.0, 0.0}, kRamped, l.u_in, l.u_out).applied);
  EXPECT_EQ(a.corrected_steps(), 1u);
}

}  // namespace
}  // namespace wavebroker::server
