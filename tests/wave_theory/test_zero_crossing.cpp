// Zero-up-crossing analysis: wave heights of a hand-made signal, counted by hand.

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "wave_theory/zero_crossing.hpp"

namespace wavebroker::waves {
namespace {

TEST(ZeroUpCrossings, HeightsRunFromOneUpCrossingToTheNext) {
  ZeroUpCrossings c;
  // Up-crossings at 0.2 (after -0.5), 0.0 (after -0.2: a sample on the level counts) and 0.1.
  for (double eta : {-0.5, 0.2, 1.0, 0.3, -0.4, -1.0, -0.2, 0.0, 2.0, -3.0, -1.0, 0.1}) c.add(eta);
  EXPECT_EQ(c.waves, 2u);
  EXPECT_EQ(c.sum_H, (1.0 - -1.0) + (2.0 - -3.0));  // crest minus trough of each wave
  EXPECT_EQ(c.mean_height(), 3.5);
}

TEST(ZeroUpCrossings, NoCompletedWaveGivesNaN) {
  ZeroUpCrossings c;
  for (double eta : {-1.0, 1.0, -1.0}) c.add(eta);  // one up-crossing: a wave begun, none ended
  EXPECT_EQ(c.waves, 0u);
  EXPECT_TRUE(std::isnan(c.mean_height()));
}

TEST(ZeroUpCrossings, ClearingTheTotalsKeepsTheWaveInProgress) {
  ZeroUpCrossings c;
  for (double eta : {-1.0, 1.0, -1.0, 1.0, 0.5}) c.add(eta);
  ASSERT_EQ(c.waves, 1u);
  c.clear_totals();
  for (double eta : {-2.0, 0.5}) c.add(eta);  // the wave begun at the second 1.0 ends here
  EXPECT_EQ(c.waves, 1u);
  EXPECT_EQ(c.mean_height(), 1.0 - -2.0);
}

TEST(ZeroUpCrossings, SampledSineGivesTwiceTheAmplitude) {
  // 40 samples per period from phase -0.225 periods to 4.775: up-crossings at periods 0 to 4
  // (4 completed waves); crests and troughs fall on samples (sin at odd multiples of pi/2 is
  // +-1 to round-off), so H = 2a to round-off.
  const double a = 0.05;
  ZeroUpCrossings c;
  for (int i = 0; i <= 5 * 40; ++i) c.add(a * std::sin(2.0 * std::numbers::pi * (i - 9) / 40.0));
  EXPECT_EQ(c.waves, 4u);
  EXPECT_NEAR(c.mean_height(), 2.0 * a, 1e-15);
}

}  // namespace
}  // namespace wavebroker::waves
