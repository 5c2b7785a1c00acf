// Session state machine without sockets: the normal exchange, every bad-input case, control.

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "support/frames.hpp"
#include "wave_sources/linear_wave.hpp"
#include "wave_sources/source_factory.hpp"

namespace wavebroker::server {
namespace {

using namespace testing_support;
using protocol::ErrorCode;
using protocol::MessageType;
using ::testing::HasSubstr;

constexpr const char* kSecret = "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef";

SessionConfig config() {
  SessionConfig c;
  c.default_source = airy();
  c.control_secret = kSecret;
  return c;
}

void expect_error_frame(const Outcome& o, ErrorCode code, const char* text) {
  const Reply r = only_frame(o);
  ASSERT_EQ(r.type, MessageType::error);
  const auto e = protocol::decode_error(r.payload);
  EXPECT_EQ(e.code, code) << e.message;
  EXPECT_THAT(e.message, HasSubstr(text));
  EXPECT_EQ(o.after, After::close);
}

class SessionLogicTest : public ::testing::Test {
 protected:
  SessionLogic logic{1, config()};
  protocol::Scene scene = plain_flume();  // serving the source as it is; eqs. 15-16 elsewhere

  protocol::Welcome start(nlohmann::json source = nullptr) {
    const Reply r = only_frame(feed(logic, hello(scene, std::move(source))));
    EXPECT_EQ(r.type, MessageType::welcome);
    return protocol::decode_welcome(r.payload);
  }
  protocol::StepRequest request(std::uint64_t k) {
    return {k, scene.t_start + static_cast<double>(k) * scene.dt_coupling, scene.dt_coupling,
            std::vector<double>(scene.gauge_x.size(), 0.0), {}};
  }
  protocol::StepReply step(std::uint64_t k) {
    const Reply r = only_frame(feed(logic, request(k)));
    EXPECT_EQ(r.type, MessageType::step_reply);
    return protocol::decode_step_reply(r.payload);
  }
  void expect_error(const Outcome& o, ErrorCode code, const char* text) {
    expect_error_frame(o, code, text);
    EXPECT_TRUE(logic.closed());
  }
};

TEST_F(SessionLogicTest, ServesTheSourceAtTheEndOfEachStep) {
  const auto w = start(airy());
  waves::LinearWave reference({0.1, 1.2, 0.4, 9.81, 0.0, 1, 0.0});
  EXPECT_EQ(w.session_id, 1u);
  EXPECT_DOUBLE_EQ(w.initial.eta_in, reference.eta(0.0, 0.0));
  for (std::uint64_t k = 0; k < 50; ++k) {
    const auto r = step(k);
    const double t_end = (k + 1) * 0.01;
    EXPECT_EQ(r.step, k);
    EXPECT_NEAR(r.values.t, t_end, 1e-12);
    EXPECT_DOUBLE_EQ(r.values.eta_in, reference.eta(0.0, r.values.t));
    ASSERT_EQ(r.values.u_in.size(), scene.inlet.z.size());
    EXPECT_DOUBLE_EQ(r.values.u_in[0], reference.u(0.0, scene.inlet.z[0], r.values.t));
    EXPECT_DOUBLE_EQ(r.values.u_out[3], reference.u(2.4, scene.outlet.z[3], r.values.t));
    EXPECT_DOUBLE_EQ(r.values.eta_target[1], reference.eta(scene.gauge_x[1], r.values.t));
  }
  EXPECT_EQ(logic.next_step(), 50u);
}

TEST_F(SessionLogicTest, LevelsAboveTheSurfaceGetTheSurfaceVelocityAndAFlag) {
  start(airy());
  const auto r = step(0);
  const double eta = r.values.eta_in;
  EXPECT_TRUE(r.flags & protocol::step_flag_clamped);
  waves::LinearWave reference({0.1, 1.2, 0.4, 9.81, 0.0, 1, 0.0});
  EXPECT_DOUBLE_EQ(r.values.u_in.back(), reference.u(0.0, eta, r.values.t));
}

TEST_F(SessionLogicTest, StepBeforeHelloIsBadState) {
  expect_error(feed(logic, request(0)), ErrorCode::bad_state, "before hello");
}

TEST(SessionLogicControl, StatusBeforeHelloIsAnsweredByTheBroker) {
  SessionConfig c = config();
  c.broker_control = [](const nlohmann::json& body) {
    return ControlJob{{{"command", body["command"]}, {"ok", true}, {"open_sessions", 3}}};
  };
  SessionLogic logic(4, c);
  const Reply r = only_frame(feed(logic, protocol::Control{{{"command", "status"}, {"auth", kSecret}}}));
  ASSERT_EQ(r.type, MessageType::control_reply);
  EXPECT_EQ(protocol::decode_control_reply(r.payload).body["open_sessions"], 3);
  EXPECT_FALSE(logic.closed());  // a control connection may go on sending controls
}

TEST(SessionLogicControl, TheListShutdownAndOtherSessionsNeedTheSecret) {
  int asked = 0;
  SessionConfig c = config();
  c.broker_control = [&asked](const nlohmann::json& body) {
    ++asked;
    return ControlJob{{{"command", body["command"]}, {"ok", true}}};
  };
  const std::vector<nlohmann::json> privileged = {
      {{"command", "status"}},
      {{"command", "status"}, {"session", 1}},
      {{"command", "swap_source"}, {"session", 1}, {"source", airy()}},
      {{"command", "shutdown"}}};
  for (const auto& body : privileged) {
    for (const auto& auth : {nlohmann::json(), nlohmann::json("wrong"), nlohmann::json(std::string(kSecret) + "0")}) {
      SessionLogic logic(4, c);
      nlohmann::json sent = body;
      if (!auth.is_null()) sent["auth"] = auth;
      expect_error_frame(feed(logic, protocol::Control{sent}), ErrorCode::unauthorized, "control secret");
      EXPECT_TRUE(logic.closed()) << sent.dump();
    }
  }
  EXPECT_EQ(asked, 0);  // nothing reached the broker
  SessionLogic logic(4, c);
  const Reply r = only_frame(feed(logic, protocol::Control{{{"command", "status"}, {"session", 1}, {"auth", kSecret}}}));
  EXPECT_EQ(protocol::decode_control_reply(r.payload).body["ok"], true);
  EXPECT_EQ(asked, 1);
}

TEST(SessionLogicControl, WithoutASecretConfiguredNoPrivilegedControlPasses) {
  SessionConfig c = config();
  c.control_secret.clear();
  SessionLogic logic(4, c);
  expect_error_frame(feed(logic, protocol::Control{{{"command", "shutdown"}, {"auth", ""}}}), ErrorCode::unauthorized, "secret");
}

TEST_F(SessionLogicTest, ASessionControlsItsOwnSourceWithoutTheSecret) {
  start();
  step(0);
  const Reply s = only_frame(feed(logic, protocol::Control{{{"command", "status"}}}));
  EXPECT_EQ(protocol::decode_control_reply(s.payload).body["session_id"], 1);
  const Reply own = only_frame(feed(logic, protocol::Control{{{"command", "swap_source"}, {"session", 1}, {"source", airy(0.05, 2.0)}}}));
  EXPECT_EQ(protocol::decode_control_reply(own.payload).body["ok"], true);
  // Its own shutdown is not its own session's business alone: the secret is needed.
  expect_error(feed(logic, protocol::Control{{{"command", "shutdown"}}}), ErrorCode::unauthorized, "secret");
}

TEST(SessionLogicControl, SwapWithoutHelloOrTargetIsRefusedAndTheConnectionStays) {
  SessionLogic logic(4, config());
  const Reply r = only_frame(feed(logic, protocol::Control{{{"command", "swap_source"}, {"source", airy()}}}));
  const auto body = protocol::decode_control_reply(r.payload).body;
  EXPECT_EQ(body["ok"], false);
  EXPECT_THAT(body["error"].get<std::string>(), HasSubstr("hello"));
  EXPECT_FALSE(logic.closed());
}

TEST_F(SessionLogicTest, StepNumbersOutOfOrderAreRejected) {
  start();
  step(0);
  expect_error(feed(logic, request(2)), ErrorCode::step_out_of_order, "expected 1");
}

TEST_F(SessionLogicTest, RepeatedStepIsRejected) {
  start();
  step(0);
  step(1);
  expect_error(feed(logic, request(1)), ErrorCode::step_out_of_order, "expected 2");
}

TEST_F(SessionLogicTest, StepTimeThatDoesNotFollowIsRejected) {
  start();
  step(0);
  auto req = request(1);
  req.t += 0.001;
  expect_error(feed(logic, req), ErrorCode::step_out_of_order, "expected 0.01");
}

TEST_F(SessionLogicTest, NonPositiveDtIsRejected) {
  start();
  auto req = request(0);
  req.dt = 0.0;
  expect_error(feed(logic, req), ErrorCode::step_out_of_order, "dt");
}

TEST_F(SessionLogicTest, NaNGaugeIsAMissingReadingInfinityIsRejected) {
  start();
  auto req = request(0);
  req.eta_gauge[1] = std::numeric_limits<double>::quiet_NaN();  // [A4]: the gauge found no water
  EXPECT_EQ(only_frame(feed(logic, req)).type, MessageType::step_reply);
  req = request(1);
  req.eta_gauge[1] = std::numeric_limits<double>::infinity();
  expect_error(feed(logic, req), ErrorCode::non_finite, "eta_gauge[1]");
}

TEST_F(SessionLogicTest, InfiniteTimeIsRejected) {
  start();
  auto req = request(0);
  req.t = std::numeric_limits<double>::infinity();
  expect_error(feed(logic, req), ErrorCode::non_finite, "not finite");
}

TEST_F(SessionLogicTest, WrongNumberOfGaugesIsRejected) {
  start();
  auto req = request(0);
  req.eta_gauge.push_back(0.0);
  expect_error(feed(logic, req), ErrorCode::wrong_length, "3 gauge");
}

TEST_F(SessionLogicTest, TwoWaySamplesMustMatchTheHello) {
  scene.two_way_x = {1.0, 1.5};
  start();
  auto req = request(0);
  expect_error(feed(logic, req), ErrorCode::wrong_length, "two-way");
}

TEST_F(SessionLogicTest, UnsupportedHelloVersionIsRejected) {
  auto h = hello(scene);
  h.protocol_version = 7;
  expect_error(feed(logic, h), ErrorCode::unsupported_version, "7");
}

TEST_F(SessionLogicTest, ImpossibleSceneIsRejected) {
  scene.depth = 0.0;
  expect_error(feed(logic, hello(scene)), ErrorCode::bad_scene, "depth");
}

TEST_F(SessionLogicTest, BadSourceIsRejected) {
  expect_error(feed(logic, hello(scene, {{"kind", "airy"}, {"H", 0.1}})), ErrorCode::bad_source,
               "hello.source.T");
}

TEST_F(SessionLogicTest, SecondHelloIsBadState) {
  start();
  expect_error(feed(logic, hello(scene)), ErrorCode::bad_state, "second hello");
}

TEST_F(SessionLogicTest, BrokerMessagesSentToTheBrokerAreBadState) {
  start();
  expect_error(feed(logic, protocol::Welcome{}), ErrorCode::bad_state, "sent by the broker");
}

TEST_F(SessionLogicTest, MalformedStepPayloadIsWrongLength) {
  start();
  protocol::Bytes payload(20, 0);
  const auto h = protocol::decode_header(protocol::encode_header(MessageType::step_request, payload));
  expect_error(logic.on_frame(h, payload), ErrorCode::wrong_length, "step_request");
}

TEST_F(SessionLogicTest, TimeoutClosesTheSession) {
  start();
  expect_error(logic.on_timeout(60.0), ErrorCode::timeout, "no frame from the client for 60 s");
}

TEST_F(SessionLogicTest, ByeIsAnsweredWithByeAndCloses) {
  start();
  step(0);
  const auto o = feed(logic, protocol::Bye{"done"});
  EXPECT_EQ(only_frame(o).type, MessageType::bye);
  EXPECT_EQ(o.after, After::close);
  EXPECT_TRUE(logic.closed());
}

TEST_F(SessionLogicTest, StatusReportsStepTimeAndSource) {
  start();
  step(0);
  step(1);
  const Reply r = only_frame(feed(logic, protocol::Control{{{"command", "status"}}}));
  ASSERT_EQ(r.type, MessageType::control_reply);
  const auto body = protocol::decode_control_reply(r.payload).body;
  EXPECT_EQ(body["ok"], true);
  EXPECT_EQ(body["step"], 2);
  EXPECT_NEAR(body["t"].get<double>(), 0.02, 1e-12);
  EXPECT_EQ(body["source"]["kind"], "airy");
  EXPECT_TRUE(body["open_sessions"].is_number_unsigned());  // one type per field
  EXPECT_FALSE(body.contains("sessions"));                  // the array is the broker's status
  EXPECT_FALSE(body.contains("absorption"));                // plain_flume: no absorption
}

TEST_F(SessionLogicTest, SourceDepthIsRefusedInHelloAndSwap) {
  nlohmann::json deep = airy();
  deep["depth"] = 0.4;  // even the scene's own depth: the spec does not give it
  const auto e = only_frame(feed(logic, hello(scene, deep)));
  ASSERT_EQ(e.type, MessageType::error);
  const auto err = protocol::decode_error(e.payload);
  EXPECT_EQ(err.code, ErrorCode::bad_source);
  EXPECT_THAT(err.message, HasSubstr("hello.source.depth: not allowed: the source's depth is hello.scene.depth"));

  SessionLogic other{2, config()};
  ASSERT_EQ(only_frame(feed(other, hello(scene, airy()))).type, MessageType::welcome);
  const auto body = protocol::decode_control_reply(
      only_frame(feed(other, protocol::Control{{{"command", "swap_source"}, {"source", deep}}})).payload).body;
  EXPECT_EQ(body["ok"], false);
  EXPECT_THAT(body["error"].get<std::string>(), HasSubstr("control.source.depth: not allowed"));
  EXPECT_FALSE(other.closed());
}

TEST_F(SessionLogicTest, FadeTimeOutsideItsRangeIsRefusedAndTheSessionGoesOn) {
  start();
  const auto swap = [&](double fade_time) {
    const Reply r = only_frame(feed(logic, protocol::Control{{{"command", "swap_source"},
                                                              {"source", airy(0.05, 2.0)},
                                                              {"fade_time", fade_time}}}));
    return protocol::decode_control_reply(r.payload).body;
  };
  for (double bad : {-0.001, 3600.001, 1e300}) {
    const auto body = swap(bad);
    EXPECT_EQ(body["ok"], false) << bad;
    EXPECT_THAT(body["error"].get<std::string>(), HasSubstr("control.fade_time: ")) << bad;
    EXPECT_THAT(body["error"].get<std::string>(), HasSubstr("lies outside [0, 3600] s")) << bad;
  }
  EXPECT_FALSE(logic.closed());
  EXPECT_EQ(swap(3600.0)["ok"], true);  // the ends are in
  EXPECT_EQ(swap(0.0)["ok"], true);
  step(0);
}

TEST_F(SessionLogicTest, ClientErrorFramesAreAnsweredWithNothing) {
  start();
  const auto o = feed(logic, protocol::ErrorMessage{ErrorCode::internal, "the solver crashed"});
  EXPECT_TRUE(o.frames.empty());
  EXPECT_EQ(o.after, After::close);
  EXPECT_TRUE(logic.closed());
  // An unreadable one too.
  SessionLogic other{2, config()};
  const std::string junk = "not json";
  const auto f = protocol::encode_frame(MessageType::error, protocol::Bytes(junk.begin(), junk.end()));
  const auto view = protocol::next_frame(f);
  const auto o2 = other.on_frame(view->header, view->payload);
  EXPECT_TRUE(o2.frames.empty());
  EXPECT_EQ(o2.after, After::close);
}

TEST_F(SessionLogicTest, WelcomeNamesTheSourcesPeriod) {
  EXPECT_EQ(start(airy(0.1, 1.3)).period, 1.3);
  SessionLogic other{2, config()};
  const nlohmann::json still = {{"kind", "fnpf"}, {"x0", -4.0}, {"length", 12.0}, {"dx", 0.05},
                                {"levels", 9}, {"dt", 0.012}};
  const Reply r = only_frame(feed(other, hello(scene, still)));
  ASSERT_EQ(r.type, MessageType::welcome);
  EXPECT_FALSE(protocol::decode_welcome(r.payload).period);  // no target, no period
}

// A source whose description would not fit a welcome (PROTOCOL.md [H8]).
class WordySource final : public waves::WaveSource {
 public:
  double eta(double, double) const override { return 0.0; }
  double u(double, double, double) const override { return 0.0; }
  double w(double, double, double) const override { return 0.0; }
  nlohmann::json describe() const override { return {{"kind", "wordy"}, {"text", std::string(40000, 'w')}}; }
  double depth() const override { return 0.4; }
};

TEST(SessionSources, DescriptionOverTheLimitIsRefused) {
  const auto e = [] {
    try {
      described_with_advice(WordySource{}, 1);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(none)");
  }();
  EXPECT_THAT(e, HasSubstr("the source's description has 40026 bytes, more than the 32768 a welcome may carry"));
}

TEST_F(SessionLogicTest, SwapSourceCrossFadesWithoutAJump) {
  start(airy(0.1, 1.2));
  double last = 0.0;
  std::uint64_t k = 0;
  for (; k < 100; ++k) last = step(k).values.eta_in;
  const Reply r = only_frame(feed(
      logic, protocol::Control{{{"command", "swap_source"}, {"source", airy(0.05, 2.0)}, {"fade_time", 1.0}}}));
  const auto body = protocol::decode_control_reply(r.payload).body;
  ASSERT_EQ(body["ok"], true) << body.dump();
  EXPECT_NEAR(body["t_to"].get<double>(), 2.0, 1e-9);  // t = 1.0 s + the fade_time given
  // Largest |d eta/dt| either wave or the blend can have: a1 w1 + a2 w2 + (a1 + a2) pi / (2 T_f).
  const double bound = 0.05 * 2 * M_PI / 1.2 + 0.025 * 2 * M_PI / 2.0 + 0.075 * M_PI / 2.0;
  bool saw_fade = false;
  for (; k < 400; ++k) {
    const auto s = step(k);
    saw_fade |= (s.flags & protocol::step_flag_crossfade) != 0;
    EXPECT_LE(std::abs(s.values.eta_in - last) / 0.01, bound) << "step " << k;
    last = s.values.eta_in;
  }
  EXPECT_TRUE(saw_fade);
  // After the fade, exactly the new source.
  waves::LinearWave next({0.05, 2.0, 0.4, 9.81, 0.0, 1, 0.0});
  EXPECT_DOUBLE_EQ(last, next.eta(0.0, 4.0));
  const auto st = protocol::decode_control_reply(
      only_frame(feed(logic, protocol::Control{{{"command", "status"}}})).payload).body;
  EXPECT_EQ(st["source"]["T"], 2.0);
}

TEST_F(SessionLogicTest, SwapFadesOverOnePeriodOfTheNewSourceByDefault) {
  start(airy(0.1, 1.2));
  for (std::uint64_t k = 0; k < 10; ++k) step(k);
  const Reply r = only_frame(feed(logic, protocol::Control{{{"command", "swap_source"}, {"source", airy(0.05, 1.7)}}}));
  const auto body = protocol::decode_control_reply(r.payload).body;
  EXPECT_NEAR(body["t_to"].get<double>() - body["t_from"].get<double>(), 1.7, 1e-12);
}

TEST_F(SessionLogicTest, SwapDuringASwapStaysContinuous) {
  start(airy(0.1, 1.2));
  std::uint64_t k = 0;
  double last = 0.0;
  for (; k < 50; ++k) last = step(k).values.eta_in;
  auto swap = [&](nlohmann::json source) {
    const Reply r = only_frame(feed(logic, protocol::Control{{{"command", "swap_source"},
                                                              {"source", source},
                                                              {"fade_time", 1.0}}}));
    ASSERT_EQ(protocol::decode_control_reply(r.payload).body["ok"], true);
  };
  swap(airy(0.02, 2.0));
  for (; k < 100; ++k) last = step(k).values.eta_in;  // half-way through the first fade
  swap(airy(0.08, 1.0));
  // Bound on |d eta/dt| of any blend of the three waves: sum of a w, plus the weight rates.
  const double bound = 0.05 * 2 * M_PI / 1.2 + 0.01 * 2 * M_PI / 2.0 + 0.04 * 2 * M_PI / 1.0 +
                       2 * 0.1 * M_PI / 2.0;
  for (; k < 300; ++k) {
    const double eta = step(k).values.eta_in;
    EXPECT_LE(std::abs(eta - last) / 0.01, bound) << "step " << k;
    last = eta;
  }
  waves::LinearWave final_wave({0.08, 1.0, 0.4, 9.81, 0.0, 1, 0.0});
  EXPECT_DOUBLE_EQ(last, final_wave.eta(0.0, 3.0));
}

TEST_F(SessionLogicTest, AtMostThreeFadesRunAtOnce) {
  start(airy());
  auto swap = [&] {
    const Reply r = only_frame(feed(logic, protocol::Control{{{"command", "swap_source"},
                                                              {"source", airy(0.05, 2.0)},
                                                              {"fade_time", 10.0}}}));
    return protocol::decode_control_reply(r.payload).body;
  };
  EXPECT_EQ(swap()["ok"], true);
  EXPECT_EQ(swap()["ok"], true);
  EXPECT_EQ(swap()["ok"], true);
  const auto fourth = swap();
  EXPECT_EQ(fourth["ok"], false);
  EXPECT_THAT(fourth["error"].get<std::string>(), HasSubstr("three swaps are already fading"));
  step(0);  // and the session still serves
}

TEST_F(SessionLogicTest, RejectedSwapKeepsTheSessionAndTheSource) {
  start();
  step(0);
  const Reply r = only_frame(feed(
      logic, protocol::Control{{{"command", "swap_source"}, {"source", {{"kind", "airy"}, {"H", 0.1}}}}}));
  const auto body = protocol::decode_control_reply(r.payload).body;
  EXPECT_EQ(body["ok"], false);
  EXPECT_THAT(body["error"].get<std::string>(), HasSubstr("control.source.T"));
  EXPECT_FALSE(logic.closed());
  step(1);
}

TEST_F(SessionLogicTest, ShutdownCommandAsksTheBrokerToStop) {
  start();
  const auto o = feed(logic, protocol::Control{{{"command", "shutdown"}, {"auth", kSecret}}});
  EXPECT_EQ(o.after, After::shutdown_broker);
  // The requester gets its control_reply, then its bye, like every other session.
  ASSERT_EQ(o.frames.size(), 2u);
  EXPECT_EQ(protocol::next_frame(o.frames[0])->header.type, MessageType::control_reply);
  const auto bye = protocol::next_frame(o.frames[1]);
  EXPECT_EQ(bye->header.type, MessageType::bye);
  EXPECT_EQ(protocol::decode_bye(bye->payload).reason, "shutdown");
  EXPECT_TRUE(logic.closed());
  EXPECT_TRUE(logic.on_shutdown().frames.empty());  // the broker's later shutdown adds nothing
}


TEST_F(SessionLogicTest, SwapsToTheFnpfModelWithoutAJumpAndThenServesIt) {
  // The bundled FNPF model as a run-time source: a flume from x = -4 m around the SPH domain
  // (inlet 0 m, outlet 2.4 m), generation -4..-2 m, absorption 4..8 m. The swap starts it from
  // rest at t = 0, runs it up to the session's time, and cross-fades into it.
  const nlohmann::json fnpf = {
      {"kind", "fnpf"}, {"x0", -4.0}, {"length", 12.0}, {"dx", 0.05}, {"levels", 9}, {"dt", 0.012},
      {"generation", {{"x_begin", -4.0}, {"x_end", -2.0}}},
      {"absorption", {{"x_begin", 4.0}, {"x_end", 8.0}}},
      {"target", {{"kind", "airy"}, {"H", 0.05}, {"T", 1.2}}}};
  start(airy(0.05, 1.2));
  double last = 0.0;
  std::uint64_t k = 0;
  for (; k < 100; ++k) last = step(k).values.eta_in;
  const Reply r = only_frame(feed(
      logic, protocol::Control{{{"command", "swap_source"}, {"source", fnpf}, {"fade_time", 1.0}}}));
  ASSERT_EQ(protocol::decode_control_reply(r.payload).body["ok"], true);
  // |d eta/dt| of either wave is at most a w (1 + a few % for the FNPF wave's harmonics).
  const double bound = 1.2 * 0.025 * 2 * M_PI / 1.2 + 0.05 * M_PI / 2.0;
  protocol::StepReply s{};
  for (; k < 300; ++k) {
    s = step(k);
    EXPECT_LE(std::abs(s.values.eta_in - last) / 0.01, bound) << "step " << k;
    last = s.values.eta_in;
  }
  // After the fade: exactly what the FNPF source gives on its own.
  auto reference = waves::make_source(fnpf, 0.4, 9.81);
  reference->advance_to(s.values.t);
  EXPECT_DOUBLE_EQ(s.values.eta_in, reference->eta(0.0, s.values.t));
  EXPECT_DOUBLE_EQ(s.values.u_out[3], reference->u(2.4, scene.outlet.z[3], s.values.t));
  const auto st = protocol::decode_control_reply(
      only_frame(feed(logic, protocol::Control{{{"command", "status"}}})).payload).body;
  EXPECT_EQ(st["source"]["kind"], "fnpf");
}

TEST_F(SessionLogicTest, AnFnpfSwapThatWouldStallTheBrokerIsRefusedAndTheOldSourceRuns) {
  // At t = 1 s a model started from rest must catch up 1 s first; with max_catch_up 0.5 s the
  // swap is refused with the reason, and the running Airy wave is served on unchanged.
  nlohmann::json fnpf = {{"kind", "fnpf"}, {"x0", -4.0}, {"length", 12.0}, {"dx", 0.05},
                         {"levels", 9}, {"dt", 0.012}, {"max_catch_up", 0.5}};
  start(airy(0.05, 1.2));
  std::uint64_t k = 0;
  for (; k < 100; ++k) step(k);
  const Reply r = only_frame(feed(logic, protocol::Control{{{"command", "swap_source"}, {"source", fnpf}}}));
  const auto body = protocol::decode_control_reply(r.payload).body;
  EXPECT_EQ(body["ok"], false);
  EXPECT_THAT(body["error"].get<std::string>(), HasSubstr("max_catch_up"));
  const auto s = step(k);
  waves::LinearWave reference({0.05, 1.2, 0.4, 9.81, 0.0, 1, 0.0});
  EXPECT_DOUBLE_EQ(s.values.eta_in, reference.eta(0.0, s.values.t));
}

}  // namespace
}  // namespace wavebroker::server
