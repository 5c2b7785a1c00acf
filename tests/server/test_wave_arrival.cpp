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
  EXPECT_NEAR(group_velocity({{"T", 1.0}}, 100.0, kG), kG / (4.0 * std::numbers::pi), 1e-9);
  EXPECT_NEAR(group_velocity({{"Tp", 200.0}}, 0.1, kG), std::sqrt(kG * 0.1),
              1e-3 * std::sqrt(kG * 0.1));
  // The paper's wave, T = 1.2 s in d = 0.4 m: n = (1 + 2kd / sinh 2kd) / 2, c_g = n omega / k,
  // with k from the dispersion relation by fixed-point iteration (not the source's Newton).
  const double omega = 2.0 * std::numbers::pi / 1.2;
  double k = omega * omega / kG;
  for (int i = 0; i < 100; ++i) k = omega * omega / (kG * std::tanh(k * 0.4));
  const double n = 0.5 * (1.0 + 2.0 * k * 0.4 / std::sinh(2.0 * k * 0.4));
  EXPECT_NEAR(group_velocity({{"T", 1.2}}, 0.4, kG), n * omega / k, 1e-9);
  EXPECT_NEAR(group_velocity({{"kind", "replay"}}, 0.4, kG), std::sqrt(kG * 0.4), 1e-12);
}

TEST(WaveArrival, EachGaugeStartsWhenTheFirstFullWaveHasPassedIt) {
  const auto src = waves::make_source(
      {{"kind", "airy"}, {"H", 0.1}, {"T", 1.2}, {"ramp_periods", 2}}, 0.4, kG);
  protocol::Scene scene;
  scene.depth = 0.4;
  scene.inlet.x = 1.0;
  scene.gauge_x = {1.0, 3.0, -1.0};
  const double cg = group_velocity(src->describe(), 0.4, kG);
  const auto t = check_start_times(*src, src->describe(), scene, 1.2);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_NEAR(t[0], 2.4 + 1.2, 1e-3);
  EXPECT_NEAR(t[1], 2.4 + 2.0 / cg + 1.2, 1e-3);
  EXPECT_NEAR(t[2], t[1], 1e-12);  // distance from the inlet, either side
}

}  // namespace
}  // namespace wavebroker::server
