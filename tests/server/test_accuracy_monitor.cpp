// Live accuracy checks: per-window RMS/max error, K_D from zero-up-crossing heights, drift,
// inlet reflection estimate, and the short verdict lines against their targets, against
// hand-computed values.

#include <cmath>
#include <limits>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/accuracy_monitor.hpp"

namespace wavebroker::server {
namespace {

using ::testing::HasSubstr;

constexpr double kT = 1.2, kA = 0.05, kDt = 0.01, kH = 0.02;

double wave(double t) { return kA * std::sin(2.0 * std::numbers::pi * t / kT); }

/// Feeds `periods` periods of the sine as target and scale * sine + offset as measured, at both
/// gauges; returns the windows closed, in order.
std::vector<CheckWindow> run(double scale, double offset, int periods) {
  AccuracyMonitor m(2, kT, kH);
  std::vector<CheckWindow> out;
  const int n = static_cast<int>(std::lround(periods * kT / kDt));
  for (int k = 0; k <= n; ++k) {
    const double t = k * kDt, g = wave(t), e = scale * g + offset;
    if (m.add(t, std::vector{e, e}, std::vector{g, g})) out.push_back(m.last());
  }
  return out;
}

TEST(AccuracyMonitor, OneWindowPerPeriod) {
  const auto w = run(1.0, 0.0, 5);
  ASSERT_EQ(w.size(), 5u);  // t = 6 T opens the sixth window, closing the fifth
  EXPECT_NEAR(w[0].t_begin, 0.0, 1e-12);
  EXPECT_NEAR(w[0].t_end, kT - kDt, 1e-12);
  EXPECT_NEAR(w[1].t_begin, kT, 1e-12);
  EXPECT_EQ(w[0].gauges[0].samples, 120u);
}

TEST(AccuracyMonitor, MeasuredEqualToTargetGivesKd1AndNoError) {
  const auto w = run(1.0, 0.0, 5);
  const GaugeCheck& g = w.back().gauges[1];
  EXPECT_EQ(g.rms_error, 0.0);
  EXPECT_EQ(g.max_error, 0.0);
  EXPECT_EQ(g.mean_error, 0.0);
  EXPECT_GE(g.waves_target, 1u);
  EXPECT_NEAR(g.k_d, 1.0, 1e-12);
  EXPECT_NEAR(g.H_target, 2 * kA, 2 * kA * 1e-3);  // sampled crest and trough
  EXPECT_EQ(w.back().reflection_in, 0.0);
  EXPECT_THAT(check_lines(w.back()),
              ::testing::ElementsAre("WG_in t 4.8-5.99 s: K_D 1.000 PASS (0.95-1.05), RMS 0 H PASS (<= 0.1 H)",
                                     "WG_out t 4.8-5.99 s: K_D 1.000 PASS (0.95-1.05), RMS 0 H PASS (<= 0.1 H)"));
  // No complete wave yet in the first window: K_D is not known.
  EXPECT_TRUE(std::isnan(w.front().gauges[0].k_d));
}

TEST(AccuracyMonitor, ScaledSineGivesKdAndRmsErrorByHand) {
  const auto w = run(0.8, 0.0, 5);
  const GaugeCheck& g = w.back().gauges[0];
  EXPECT_NEAR(g.k_d, 0.8, 1e-12);
  // e = -0.2 A sin: over whole sampled periods mean sin^2 = 1/2, so rms = 0.2 A / sqrt 2.
  EXPECT_NEAR(g.rms_error, 0.2 * kA / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(g.rms_target, kA / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(g.max_error, 0.2 * kA, 1e-12);  // the crest is sampled (T / dt = 120)
  EXPECT_NEAR(w.back().reflection_in, 0.2, 1e-10);
  EXPECT_NEAR(g.mean_error, 0.0, 1e-15);
  // K_D 0.8 is out of its band; RMS / H = (0.2 A / sqrt 2) / (2 A) = 0.0707 is within 0.1.
  const GaugeVerdict v = gauge_verdict(g);
  EXPECT_FALSE(v.k_d_pass);
  EXPECT_NEAR(v.rms_over_H, 0.1 / std::sqrt(2.0), 1e-4);  // H_target from samples: 2 A to 1e-3
  EXPECT_TRUE(v.rms_pass);
  EXPECT_FALSE(v.pass());
  EXPECT_THAT(check_lines(w.back())[0], HasSubstr("K_D 0.800 FAIL (0.95-1.05), RMS 0.0707 H PASS"));
}

TEST(AccuracyMonitor, VerdictsAtTheEdgesOfTheTargets) {
  GaugeCheck g;
  g.samples = 100;
  g.H_target = 0.1;
  for (const auto& [k_d, pass] : {std::pair{0.95, true}, {1.05, true}, {0.9499, false}, {1.0501, false}}) {
    g.k_d = k_d;
    g.rms_error = 0.0;
    EXPECT_EQ(gauge_verdict(g).k_d_pass, pass) << k_d;
  }
  g.k_d = 1.0;
  g.rms_error = 0.01;  // 0.1 H exactly
  EXPECT_TRUE(gauge_verdict(g).rms_pass);
  g.rms_error = 0.0101;
  EXPECT_FALSE(gauge_verdict(g).rms_pass);
  EXPECT_FALSE(gauge_verdict(g).pass());
  g.k_d = std::numeric_limits<double>::quiet_NaN();  // no complete wave: K_D neither passes nor fails
  g.rms_error = 0.005;
  EXPECT_TRUE(gauge_verdict(g).pass());
}

TEST(AccuracyMonitor, RmsMaxAndDriftOfAFewSamplesByHand) {
  AccuracyMonitor m(1, 1.0, 0.01);
  const double errors[] = {0.001, 0.002, -0.003, 0.004};  // targets 0
  for (int k = 0; k < 4; ++k) {
    EXPECT_FALSE(m.add(0.25 * k, std::vector{errors[k]}, std::vector{0.0}));
  }
  EXPECT_TRUE(m.add(1.0, std::vector{0.0}, std::vector{0.0}));
  const GaugeCheck& g = m.last().gauges[0];
  EXPECT_NEAR(g.rms_error, std::sqrt((1 + 4 + 9 + 16) / 4.0) * 1e-3, 1e-15);
  EXPECT_NEAR(g.max_error, 0.004, 1e-15);
  EXPECT_NEAR(g.mean_error, 0.001, 1e-15);  // (1 + 2 - 3 + 4) / 4 mm
  EXPECT_TRUE(std::isnan(m.last().reflection_in));  // target has no energy
}

TEST(AccuracyMonitor, DriftIsTheMeanOffsetOfTheMeasuredLevel) {
  const auto w = run(1.0, 0.003, 3);
  EXPECT_NEAR(w.back().gauges[0].mean_error, 0.003, 1e-12);
  EXPECT_NEAR(w.back().gauges[0].rms_error, 0.003, 1e-12);
}

TEST(AccuracyMonitor, NonFiniteReadingsAreCountedLeftOutAndSaid) {
  AccuracyMonitor m(2, 1.0, 0.01);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.add(0.0, std::vector{0.001, nan}, std::vector{0.0, 0.0});
  m.add(0.5, std::vector{0.003, 0.0}, std::vector{0.0, 0.0});
  ASSERT_TRUE(m.finish());
  const auto& w = m.last();
  EXPECT_EQ(w.gauges[0].samples, 2u);
  EXPECT_EQ(w.gauges[1].samples, 1u);
  EXPECT_EQ(w.gauges[1].non_finite, 1u);
  EXPECT_EQ(w.gauges[1].max_error, 0.0);
  EXPECT_NEAR(w.gauges[0].mean_error, 0.002, 1e-15);
  const auto lines = check_lines(w);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_THAT(lines[1], HasSubstr("WG_out t 0-0.5 s: K_D n/a (0.95-1.05), RMS n/a (<= 0.1 H), "
                                  "1 readings not finite"));
  EXPECT_FALSE(m.finish());  // nothing left open
}

TEST(AccuracyMonitor, GaugesBeyondTheSecondAreNamedG1G2) {
  AccuracyMonitor m(4, 1.0, 0.01);
  m.add(0.0, std::vector{0.0, 0.0, 0.0, 0.0}, std::vector{0.0, 0.0, 0.0, 0.0});
  m.finish();
  const auto lines = check_lines(m.last());
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_THAT(lines[2], ::testing::StartsWith("G1 t 0-0 s: "));
  EXPECT_THAT(lines[3], ::testing::StartsWith("G2 t 0-0 s: "));
}

// A gauge given a start time ignores everything before it (no figures, no line), then is checked
// as any other.
TEST(AccuracyMonitor, GaugeIsIgnoredBeforeItsStart) {
  AccuracyMonitor m(2, kT, kH);
  m.set_start(1, 2.0 * kT);
  std::vector<CheckWindow> w;
  for (int k = 0; k <= 480; ++k) {
    const double t = k * kDt, g = wave(t);
    // gauge 1 reads still water (an error of a whole amplitude) until its start
    const double far = t < 2.0 * kT ? 0.0 : g;
    if (m.add(t, std::vector{g, far}, std::vector{g, g})) w.push_back(m.last());
  }
  ASSERT_EQ(w.size(), 4u);
  EXPECT_EQ(w[0].gauges[1].samples, 0u);
  EXPECT_TRUE(std::isnan(w[0].gauges[1].rms_error));
  ASSERT_EQ(check_lines(w[0]).size(), 1u);  // WG_in only
  EXPECT_THAT(check_lines(w[0])[0], ::testing::StartsWith("WG_in "));
  EXPECT_EQ(w[2].gauges[1].samples, 120u);
  EXPECT_EQ(w[2].gauges[1].rms_error, 0.0);
  EXPECT_NEAR(w[3].gauges[1].k_d, 1.0, 1e-12);
}

}  // namespace
}  // namespace wavebroker::server
