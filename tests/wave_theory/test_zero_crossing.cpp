// Zero-up-crossing analysis: wave heights of a hand-made signal, counted by hand.

#include <cmath>
#include <fstream>
#include <numbers>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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


// The test vectors the validation package's zero crossings are checked against
// (validation/tests/data/wave_analysis_cases.json): the broker's live checks count the same waves
// with the same mean height, within each case's tolerance, about the signal's mean level (the
// package crosses the record's mean level, ZeroUpCrossings the level it is given: here the
// signal's own, so that a first sample on the level is not a round-off crossing).
TEST(ZeroUpCrossings, AgreesWithTheValidationPackagesTestVectors) {
  std::ifstream in(WAVEBROKER_ROOT_DIR "/validation/tests/data/wave_analysis_cases.json");
  ASSERT_TRUE(in) << "no test vectors";
  const auto cases = nlohmann::json::parse(in)["cases"];
  ASSERT_GE(cases.size(), 5u);
  for (const auto& c : cases) {
    const auto& sig = c["signal"];
    const double T = sig["T"], t0 = sig["t0"], dt = sig["dt"], mean = sig["mean"];
    const int n = sig["n"];
    std::vector<double> eta(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      const double t = t0 + k * dt;
      double env = 1.0;
      if (sig.contains("amplitude_by_period")) {
        env = sig["amplitude_by_period"][static_cast<std::size_t>(std::floor((t - t0) / T))];
      }
      double v = mean;
      for (const auto& comp : sig["components"]) {
        const double A = comp["A"], phase = comp["phase"], harmonic = comp["n"];
        v += A * env * std::cos(2.0 * std::numbers::pi * harmonic * t / T + phase);
      }
      eta[static_cast<std::size_t>(k)] = v;
    }
    ZeroUpCrossings z;
    for (double v : eta) z.add(v - mean);
    const auto heights = c["expected"]["heights"].get<std::vector<double>>();
    const double expected = std::accumulate(heights.begin(), heights.end(), 0.0) / heights.size();
    EXPECT_EQ(z.waves, heights.size()) << c["name"];
    EXPECT_NEAR(z.mean_height(), expected, c["height_tol"].get<double>()) << c["name"];
  }
}

}  // namespace
}  // namespace wavebroker::waves
