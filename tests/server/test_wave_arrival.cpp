// When the live checks start at each gauge: ramp end, linear group velocity, arrival times.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "server/wave_arrival.hpp"
#include "wave_sources/source_factory.hpp"

namespace wavebroker::server {
namespace {

constexpr double kG = 9.81;

TEST(WaveArrival, RampEndIsFoundToAMillisecond) {
  const auto ramped = waves::make_source(
      {{"kind", "airy"}, {"H", 0.1}, {"T", 1.2}, {"ramp_periods", 2}}, 0.4, kG);
  EXPECT_NEAR(ramp_end(*ramped), 2.4, 1e-3);
  const auto steady = waves::make_source({{"kind", "airy"}, {"H", 0.1}, {"T", 1.2}}, 0.4, kG);
  EXPECT_EQ(ramp_end(*steady), 0.0);
}

TEST(WaveArrival, GroupVelocityHasItsDeepAndShallowLimits) {
  // Deep water: c_g = g T / (4 pi); shallow water: sqrt(g d) (Dean & Dalrymple 1991, 4.71).
  EXPECT_NEAR(group_velocity(1.0, 100.0, kG), kG / (4.0 * std::numbers::pi), 1e-9);
  EXPECT_NEAR(group_velocity(200.0, 0.1, kG), std::sqrt(kG * 0.1),
              1e-3 * std::sqrt(kG * 0.1));
  // The paper's wave, T = 1.2 s in d = 0.4 m: n = (1 + 2kd / sinh 2kd) / 2, c_g = n omega / k,
  // with k from the dispersion relation by fixed-point iteration (not the source's Newton).
  const double omega = 2.0 * std::numbers::pi / 1.2;
  double k = omega * omega / kG;
  for (int i = 0; i < 100; ++i) k = omega * omega / (kG * std::tanh(k * 0.4));
  const double n = 0.5 * (1.0 + 2.0 * k * 0.4 / std::sinh(2.0 * k * 0.4));
  EXPECT_NEAR(group_velocity(1.2, 0.4, kG), n * omega / k, 1e-9);
  EXPECT_NEAR(group_velocity(std::nullopt, 0.4, kG), std::sqrt(kG * 0.4), 1e-12);
}

TEST(WaveArrival, SourcesNameTheirPeriod) {
  EXPECT_EQ(waves::make_source({{"kind", "airy"}, {"H", 0.1}, {"T", 1.2}}, 0.4, kG)->period(), 1.2);
  EXPECT_EQ(waves::make_source({{"kind", "stokes5"}, {"H", 0.1}, {"T", 1.3}}, 0.4, kG)->period(), 1.3);
  EXPECT_EQ(waves::make_source({{"kind", "irregular"}, {"Hs", 0.05}, {"Tp", 1.4}}, 0.4, kG)->period(), 1.4);
  EXPECT_NEAR(*waves::make_source({{"kind", "streamfunction"}, {"H", 0.1}, {"T", 1.2}}, 0.4, kG)->period(),
              1.2, 1e-12);  // solved for, to the solver's tolerance
  // The FNPF model: its generation target's period; without a target, none.
  const nlohmann::json still = {{"kind", "fnpf"}, {"x0", -4.0}, {"length", 12.0}, {"dx", 0.05},
                                {"levels", 9}, {"dt", 0.012}};
  EXPECT_FALSE(waves::make_source(still, 0.4, kG)->period());
  nlohmann::json driven = still;
  driven["generation"] = {{"x_begin", -4.0}, {"x_end", -2.0}};
  driven["target"] = {{"kind", "airy"}, {"H", 0.05}, {"T", 1.1}};
  EXPECT_EQ(waves::make_source(driven, 0.4, kG)->period(), 1.1);
}

TEST(WaveArrival, EachGaugeStartsWhenTheFirstFullWaveHasPassedIt) {
  const auto src = waves::make_source(
      {{"kind", "airy"}, {"H", 0.1}, {"T", 1.2}, {"ramp_periods", 2}}, 0.4, kG);
  protocol::Scene scene;
  scene.depth = 0.4;
  scene.inlet.x = 1.0;
  scene.gauge_x = {1.0, 3.0, -1.0};
  const double cg = group_velocity(src->period(), 0.4, kG);
  const auto t = check_start_times(*src, scene, 1.2);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_NEAR(t[0], 2.4 + 1.2, 1e-3);
  EXPECT_NEAR(t[1], 2.4 + 2.0 / cg + 1.2, 1e-3);
  EXPECT_NEAR(t[2], t[1], 1e-12);  // distance from the inlet, either side
}

}  // namespace
}  // namespace wavebroker::server
