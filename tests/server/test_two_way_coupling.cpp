// Two-way coupling (server/two_way_coupling.hpp, paper eqs. 17-18) on the bundled FNPF model:
// the blend's shape (relaxation ends, mask, untouched outside), NaN samples, nudging with the
// fixed tau, a session that refuses two-way without the fnpf source and blends with it, and a
// body's reduced wave carried on past a mask without breaking the model.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/two_way_coupling.hpp"
#include "support/frames.hpp"
#include "wave_sources/fnpf/fnpf_source.hpp"
#include "wave_sources/source_factory.hpp"

namespace wavebroker::server {
namespace {

using namespace testing_support;
using ::testing::HasSubstr;

// Still water, no generation: the model's surface is 0 until something is blended in.
nlohmann::json still_fnpf() {
  return {{"kind", "fnpf"}, {"x0", -4.0}, {"length", 12.0}, {"dx", 0.05}, {"levels", 9}, {"dt", 0.012}};
}

// The nudging fraction of one FNPF step (dt = 0.012 s) with the fixed tau.
const double kA = 1.0 - std::exp(-0.012 / kTwoWayRelaxTime);

std::vector<double> positions(double from, double to, double step) {
  std::vector<double> x;
  for (int i = 0; from + i * step <= to + 1e-9; ++i) x.push_back(from + i * step);
  return x;
}

TEST(TwoWayCoupling, BlendFollowsEquations17And18AndLeavesTheMaskAlone) {
  auto src = waves::make_source(still_fnpf(), 0.4, 9.81);
  auto& fnpf = dynamic_cast<waves::fnpf::FnpfSource&>(*src);
  src->advance_to(0.0);
  const std::vector<double> x = positions(0.0, 2.4, 0.05);
  TwoWayCoupling tw({0.5, 1.0, 1.4}, x);
  tw.sample(0.0, std::vector<double>(x.size(), 0.01));
  tw.blend(fnpf.model());
  const auto& grid = fnpf.model().grid();
  const auto eta = fnpf.model().eta();
  for (int i = 0; i < grid.nx(); ++i) {
    const double xi = grid.x[i];
    double expected = 0.0;
    if (xi >= 0.0 && xi <= 2.4 && !(xi >= 1.0 && xi <= 1.4)) {
      // eq. (18), rising from both ends of the stretch and from both edges of the mask
      const double edge = std::min({xi, 2.4 - xi, xi < 1.0 ? 1.0 - xi : xi - 1.4});
      expected = kA * 0.01 * (edge >= 0.5 ? 1.0 : std::pow(edge / 0.5, 3.5));
    }
    EXPECT_NEAR(eta[i], expected, 1e-15) << "x = " << xi;  // round-off of a few products
  }
  EXPECT_EQ(tw.stats().blends, 1u);
  EXPECT_NEAR(tw.stats().largest_change, kA * 0.01, 1e-15);
}

TEST(TwoWayCoupling, NaNSamplesAreDroppedAndAStepWithoutAnyIsSkipped) {
  auto src = waves::make_source(still_fnpf(), 0.4, 9.81);
  auto& fnpf = dynamic_cast<waves::fnpf::FnpfSource&>(*src);
  src->advance_to(0.0);
  const std::vector<double> x = positions(0.0, 2.4, 0.05);
  std::vector<double> eta(x.size(), 0.01);
  eta[20] = std::numeric_limits<double>::quiet_NaN();  // no water found at x = 1.0 m
  TwoWayCoupling tw({0.5, 0.0, 0.0}, x);
  tw.sample(0.0, eta);
  tw.blend(fnpf.model());
  const auto& grid = fnpf.model().grid();
  const int at_1_0 = static_cast<int>(std::lround((1.0 - grid.x[0]) / grid.dx));
  // Bridged by its neighbours, both 0.01: the blend there is as if the sample had been 0.01.
  EXPECT_NEAR(fnpf.model().eta()[at_1_0], kA * 0.01, 1e-15);
  EXPECT_EQ(tw.stats().blends, 1u);

  TwoWayCoupling none({0.5, 0.0, 0.0}, x);
  none.sample(0.0, std::vector<double>(x.size(), std::numeric_limits<double>::quiet_NaN()));
  none.blend(fnpf.model());
  EXPECT_EQ(none.stats().blends, 0u);
  EXPECT_EQ(none.stats().skipped, 1u);
}

TEST(TwoWayCoupling, NudgingTakesOneMinusExpOfMinusDtOverTauOfTheDifferencePerStep) {
  auto src = waves::make_source(still_fnpf(), 0.4, 9.81);
  auto& fnpf = dynamic_cast<waves::fnpf::FnpfSource&>(*src);
  src->advance_to(0.0);
  const std::vector<double> x = positions(0.0, 2.4, 0.05);
  TwoWayCoupling tw({0.5, 0.0, 0.0}, x);
  tw.sample(0.0, std::vector<double>(x.size(), 0.01));
  const double a = kA;
  ASSERT_EQ(kTwoWayRelaxTime, 0.05);
  tw.blend(fnpf.model());
  const auto& grid = fnpf.model().grid();
  for (int i = 0; i < grid.nx(); ++i) {
    const double xi = grid.x[i], edge = std::min(xi, 2.4 - xi);
    const double f = xi < 0.0 || xi > 2.4 ? 0.0 : edge >= 0.5 ? 1.0 : std::pow(edge / 0.5, 3.5);
    EXPECT_NEAR(fnpf.model().eta()[i], a * f * 0.01, 1e-15) << "x = " << xi;
  }
  tw.blend(fnpf.model());  // the same again from there: a of what is left
  const int at_1_2 = static_cast<int>(std::lround((1.2 - grid.x[0]) / grid.dx));  // f = 1 there
  EXPECT_NEAR(fnpf.model().eta()[at_1_2], (1.0 - (1.0 - a) * (1.0 - a)) * 0.01, 1e-15);
}

// A body that takes energy out of the wave, as the broker sees it: eta_SPH is the model's own
// incident wave (H = 0.1 m, T = 1.2 s, d = 0.4 m) before the body and a wave of 0.06 m behind it,
// with 1 mm of particle noise, sampled every 0.08 m outside the mask [1.0, 2.1] m like the
// heaving box with a damper (validation/scenarios/two_way.json), without the model's smoothing. Overwriting
// (the paper's a = 1, removed) broke this model at t = 10.3 s (the surface reached the bed at
// x = 2.6 m, where the mask's ramp ends), as the damped box's recorded eta_SPH did at 14.8 s with
// smoothing; nudged with tau = 0.05 s it runs 15 s (at most 11 GMRES iterations a solve,
// measured; tau = 0.02 and 0.1 s alike) and carries the reduced wave past the SPH domain (0.062 m).
TEST(TwoWayCoupling, NudgedBlendCarriesABodysReducedWaveOnWithoutBreakingTheModel) {
  const nlohmann::json spec = {
      {"kind", "fnpf"}, {"x0", -6.0}, {"length", 22.0}, {"dx", 0.05}, {"levels", 9}, {"dt", 0.012},
      {"generation", {{"x_begin", -6.0}, {"x_end", -2.0}}}, {"absorption", {{"x_begin", 10.0}, {"x_end", 16.0}}},
      {"ramp", 2.4}, {"target", {{"kind", "streamfunction"}, {"H", 0.1}, {"T", 1.2}, {"N", 32}}}};
  auto src = waves::make_source(spec, 0.4, 9.81);
  auto& fnpf = dynamic_cast<waves::fnpf::FnpfSource&>(*src);
  std::vector<double> x = positions(0.16, 0.96, 0.08), behind = positions(2.16, 5.92, 0.08);
  x.insert(x.end(), behind.begin(), behind.end());
  protocol::TwoWaySettings s{0.5, 1.0, 2.1};
  TwoWayCoupling tw(s, x);
  tw.attach(fnpf);
  const double omega = 2.0 * std::numbers::pi / 1.2, k = 3.15;  // L = 1.99 m at d = 0.4 m
  std::mt19937 gen(1);
  std::vector<double> eta(x.size()), at_6_5;
  for (int n = 0; n < 1500; ++n) {
    const double t = 0.01 * n, r = std::clamp((t - 2.0) / 2.4, 0.0, 1.0);  // the wave's arrival
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double noise = 0.001 * std::sqrt(12.0) * (static_cast<double>(gen()) / 4294967296.0 - 0.5);
      eta[i] = r * (x[i] < 1.5 ? 0.05 : 0.03) * std::cos(k * x[i] - omega * t) + noise;
    }
    tw.sample(t, eta);
    ASSERT_NO_THROW(src->advance_to(t + 0.01)) << "t = " << t;
    if (t >= 10.5) at_6_5.push_back(src->eta(6.5, t + 0.01));
  }
  EXPECT_LE(fnpf.model().stats().max_iterations, 12);  // measured 11; overwriting stalls at 200
  const auto [lo, hi] = std::minmax_element(at_6_5.begin(), at_6_5.end());
  // The imposed 0.06 m within 10 % (measured 0.062 m), far from the model's own 0.1 m.
  EXPECT_NEAR(*hi - *lo, 0.06, 0.006);
}

TEST(TwoWayCoupling, SessionRefusesItWithoutTheFnpfSourceAndBlendsWithIt) {
  protocol::Scene scene = flume();  // SPH 0 .. 2.4 m
  scene.two_way_x = positions(0.0, 2.4, 0.05);
  scene.two_way = protocol::TwoWaySettings{0.5, 1.0, 1.4};
  scene.gauge_x = {0.08, 2.32, 0.5};  // the third where f_rel = 1 (0.5 m from the end and the mask)
  scene.absorption = false;           // the gauges read 0 below; nothing here is about eqs. 15-16
  {
    SessionLogic airy_session{1, SessionConfig{}};
    const Reply r = only_frame(feed(airy_session, hello(scene, airy())));
    ASSERT_EQ(r.type, protocol::MessageType::error);
    EXPECT_THAT(protocol::decode_error(r.payload).message, HasSubstr("needs the \"fnpf\" source"));
  }
  SessionLogic logic{2, SessionConfig{}};
  ASSERT_EQ(only_frame(feed(logic, hello(scene, still_fnpf()))).type, protocol::MessageType::welcome);
  // The SPH side reports a surface 1 cm up along its domain (NaN at one position): the FNPF
  // surface the broker serves at x = 0.5 m follows it, where a one-way session keeps still water,
  // and is what the same model nudged directly with the same samples gives, to the bit.
  std::vector<double> eta(scene.two_way_x.size(), 0.01);
  eta[3] = std::numeric_limits<double>::quiet_NaN();
  auto direct = waves::make_source(still_fnpf(), 0.4, 9.81);
  TwoWayCoupling direct_tw(*scene.two_way, scene.two_way_x);
  direct_tw.attach(dynamic_cast<waves::fnpf::FnpfSource&>(*direct));
  direct->advance_to(0.0);
  protocol::StepReply last{};
  for (std::uint64_t k = 0; k < 100; ++k) {
    const protocol::StepRequest req{k, k * scene.dt_coupling, scene.dt_coupling,
                                    std::vector<double>(scene.gauge_x.size(), 0.0), eta};
    const Reply r = only_frame(feed(logic, req));
    ASSERT_EQ(r.type, protocol::MessageType::step_reply) << k;
    last = protocol::decode_step_reply(r.payload);
    direct_tw.sample(req.t, eta);
    direct->advance_to(req.t + req.dt);
    ASSERT_EQ(last.values.eta_target[2], direct->eta(0.5, req.t + req.dt)) << k;
  }
  // Pulled more than half-way to the SPH surface in 1 s, never past it (the raised water also
  // runs off beyond the stretch, so it does not settle at 0.01 exactly).
  EXPECT_GT(last.values.eta_target[2], 0.005);
  EXPECT_LT(last.values.eta_target[2], 0.01);
  const auto st = protocol::decode_control_reply(
      only_frame(feed(logic, protocol::Control{{{"command", "status"}}})).payload).body;
  EXPECT_GE(st["two_way"]["blends"].get<int>(), 80);
  // Only the two steps the hello's advance_to(0) takes (the source keeps 1.5 of its steps
  // ahead) come before the first sample.
  EXPECT_EQ(st["two_way"]["skipped"].get<int>(), 2);
  EXPECT_LT(st["two_way"]["mean_lag"].get<double>(), 0.05);
}

}  // namespace
}  // namespace wavebroker::server
