// The step rules of PROTOCOL.md §8 as pure functions: the order of the checks, dt and time ranges
// at their edges, the time tolerance, the gauge names.

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "protocol/rules.hpp"

namespace wavebroker::protocol {
namespace {

using ::testing::HasSubstr;

Scene two_gauges() {
  Scene s;
  s.depth = 0.4;
  s.dp = 0.01;
  s.dt_coupling = 0.01;
  s.inlet = {0.0, {-0.3, 0.0}};
  s.outlet = {2.0, {-0.3, 0.0}};
  s.gauge_x = {0.1, 1.9};
  return s;
}

ProtocolError error_of(const StepRequest& r, const StepExpectation& e, const Scene& s = two_gauges()) {
  try {
    check_step(r, e, s);
  } catch (const ProtocolError& err) {
    return err;
  }
  ADD_FAILURE() << "no ProtocolError";
  return ProtocolError(ErrorCode::internal, "");
}

TEST(Rules, StepDtAndTimeRangesAtTheirEdges) {
  const Scene s = two_gauges();
  for (double dt : {1e-6, 10.0}) {
    EXPECT_NO_THROW(check_step({0, 0.0, dt, {0.0, 0.0}, {}}, {0, 0.0, 0.01}, s)) << dt;
  }
  for (double dt : {std::nextafter(1e-6, 0.0), std::nextafter(10.0, 11.0), 0.0, -0.01}) {
    const auto e = error_of({0, 0.0, dt, {0.0, 0.0}, {}}, {0, 0.0, 0.01});
    EXPECT_EQ(e.code(), ErrorCode::step_out_of_order) << dt;
    EXPECT_THAT(e.what(), HasSubstr("lies outside [1e-06, 10] s")) << dt;
  }
  // t + dt may reach +-1e6 s, not pass it.
  EXPECT_NO_THROW(check_step({7, 1e6 - 0.5, 0.5, {0.0, 0.0}, {}}, {7, 1e6 - 0.5, 0.5}, s));
  const auto e = error_of({7, 1e6 - 0.5, 0.75, {0.0, 0.0}, {}}, {7, 1e6 - 0.5, 0.5});
  EXPECT_EQ(e.code(), ErrorCode::step_out_of_order);
  EXPECT_THAT(e.what(), HasSubstr("t + dt = 1000000.25 s leaves the protocol's time range"));
  EXPECT_NO_THROW(check_step({0, -1e6, 0.01, {0.0, 0.0}, {}}, {0, -1e6, 0.01}, s));
}

TEST(Rules, ChecksComeInTheOrderOfTheText) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // A wrong step number is reported before a non-finite t, that before a bad dt, ...
  EXPECT_EQ(error_of({1, nan, 0.0, {nan}, {}}, {0, 0.0, 0.01}).code(), ErrorCode::step_out_of_order);
  EXPECT_EQ(error_of({0, nan, 0.0, {nan}, {}}, {0, 0.0, 0.01}).code(), ErrorCode::non_finite);
  EXPECT_THAT(error_of({0, 0.5, 0.0, {nan}, {}}, {0, 0.0, 0.01}).what(), HasSubstr("dt = 0 s"));
  EXPECT_THAT(error_of({0, 0.5, 0.01, {nan}, {}}, {0, 0.0, 0.01}).what(), HasSubstr("t = 0.5 s, expected 0 s"));
  EXPECT_EQ(error_of({0, 0.0, 0.01, {nan}, {}}, {0, 0.0, 0.01}).code(), ErrorCode::wrong_length);
  EXPECT_EQ(error_of({0, 0.0, 0.01, {INFINITY, 0.0}, {}}, {0, 0.0, 0.01}).code(), ErrorCode::non_finite);
  // NaN marks a missing reading in eta_gauge ([A4]), in eta_two_way only with two_way ([W3]);
  // infinity never.
  EXPECT_NO_THROW(check_step({0, 0.0, 0.01, {nan, 0.0}, {}}, {0, 0.0, 0.01}, two_gauges()));
  const auto inf = error_of({0, 0.0, 0.01, {0.0, -INFINITY}, {}}, {0, 0.0, 0.01});
  EXPECT_EQ(inf.code(), ErrorCode::non_finite);
  EXPECT_THAT(inf.what(), HasSubstr("step_request.eta_gauge[1] is -inf (NaN marks a missing reading"));
}

TEST(Rules, TimeToleranceIsRelativeAndBelowAQuarterStep) {
  // Relative 1e-9 where that is smaller than dt / 4 ...
  EXPECT_TRUE(same_time(100.0 + 0.9e-7, 100.0, 0.01));
  EXPECT_FALSE(same_time(100.0 + 1.1e-7, 100.0, 0.01));
  EXPECT_TRUE(same_time(0.5e-9, 0.0, 0.01));  // max(1, |t|): absolute 1e-9 near 0
  // ... and dt / 4 where 1e-9 |t| would let a whole step through: t = 1e6 s, dt = 1e-6 s.
  EXPECT_TRUE(same_time(1e6 + 2.3e-7, 1e6, 1e-6));    // round-off of t + dt there: 1.2e-10 s a step
  EXPECT_FALSE(same_time(1e6 + 1e-6, 1e6, 1e-6));     // one step off
  EXPECT_FALSE(same_time(1e6 + 0.26e-6, 1e6, 1e-6));
  // A client that sends t_start + k dt passes against the broker's previous t + dt for a long run.
  const double t0 = 123.456, dt = 1e-3;
  for (std::uint64_t k = 1; k < 200000; k += 997) {
    const double expected = (t0 + static_cast<double>(k - 1) * dt) + dt;
    ASSERT_TRUE(same_time(t0 + static_cast<double>(k) * dt, expected, dt)) << k;
  }
}

TEST(Rules, GaugesAreNamedWgInWgOutThenG1) {
  EXPECT_EQ(gauge_name(0), "WG_in");
  EXPECT_EQ(gauge_name(1), "WG_out");
  EXPECT_EQ(gauge_name(2), "G1");
  EXPECT_EQ(gauge_name(11), "G10");
}

}  // namespace
}  // namespace wavebroker::protocol
