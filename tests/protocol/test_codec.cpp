// Codec: every message round-trips exactly; malformed payloads fail with the right code and a
// message that names the field.

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "protocol/codec.hpp"

namespace wavebroker::protocol {
namespace {

using ::testing::HasSubstr;

Scene test_scene() {
  Scene s;
  s.g = 9.81;
  s.depth = 0.4;
  s.dp = 0.01;
  s.dt_coupling = 0.005;
  s.t_start = 1.5;
  s.inlet = {0.0, {-0.395, -0.2, 0.0, 0.05}};
  s.outlet = {6.12, {-0.395, -0.1, 0.04}};
  s.gauge_x = {0.08, 6.04};
  s.two_way_x = {1.0, 2.0, 3.0};
  return s;
}

template <class F>
ProtocolError error_of(F&& f) {
  try {
    f();
  } catch (const ProtocolError& e) {
    return e;
  }
  ADD_FAILURE() << "no ProtocolError thrown";
  return ProtocolError(ErrorCode::internal, "");
}

Bytes text(const std::string& s) { return Bytes(s.begin(), s.end()); }

TEST(Codec, HelloRoundTrips) {
  Hello m{1, "dualsphysics-adapter", test_scene(), {{"kind", "airy"}, {"H", 0.1}, {"T", 1.2}}};
  const Hello d = decode_hello(encode(m));
  EXPECT_EQ(d.protocol_version, 1);
  EXPECT_EQ(d.client_name, m.client_name);
  EXPECT_EQ(d.scene.depth, 0.4);
  EXPECT_EQ(d.scene.dt_coupling, 0.005);
  EXPECT_EQ(d.scene.t_start, 1.5);
  EXPECT_EQ(d.scene.inlet.z, m.scene.inlet.z);  // doubles survive JSON exactly
  EXPECT_EQ(d.scene.outlet.x, 6.12);
  EXPECT_EQ(d.scene.gauge_x, m.scene.gauge_x);
  EXPECT_EQ(d.scene.two_way_x, m.scene.two_way_x);
  EXPECT_EQ(d.source, m.source);
}

TEST(Codec, HelloWithoutSourceLeavesItNull) {
  Hello m{1, "c", test_scene(), nullptr};
  EXPECT_TRUE(decode_hello(encode(m)).source.is_null());
}

TEST(Codec, WelcomeRoundTrips) {
  Welcome m;
  m.session_id = 42;
  m.protocol_version = 1;
  m.broker = "wavebroker 0.1.0";
  m.source = {{"kind", "airy"}};
  m.initial = {1.5, 0.01, {0.1, 0.2}, {0.3}, {0.04, -0.02}};
  const Welcome d = decode_welcome(encode(m));
  EXPECT_EQ(d.session_id, 42u);
  EXPECT_EQ(d.broker, m.broker);
  EXPECT_EQ(d.initial.u_in, m.initial.u_in);
  EXPECT_EQ(d.initial.u_out, m.initial.u_out);
  EXPECT_EQ(d.initial.eta_target, m.initial.eta_target);
  EXPECT_EQ(d.initial.t, 1.5);
}

TEST(Codec, StepRequestRoundTripsBitExactly) {
  StepRequest m{7, 0.035, 0.005, {0.0123456789012345, -1e-300}, {1.0 / 3.0}};
  const Bytes b = encode(m);
  EXPECT_EQ(b.size(), step_request_size(2, 1));
  EXPECT_EQ(b.size(), 32u + 8u * 3u);
  const StepRequest d = decode_step_request(b);
  EXPECT_EQ(d.step, 7u);
  EXPECT_EQ(d.t, 0.035);
  EXPECT_EQ(d.dt, 0.005);
  EXPECT_EQ(d.eta_gauge, m.eta_gauge);
  EXPECT_EQ(d.eta_two_way, m.eta_two_way);
}

TEST(Codec, StepRequestCarriesNaNAsIsForTheSessionToReject) {
  StepRequest m{0, 0.0, 0.01, {std::numeric_limits<double>::quiet_NaN()}, {}};
  const StepRequest d = decode_step_request(encode(m));
  EXPECT_TRUE(std::isnan(d.eta_gauge[0]));
  EXPECT_EQ(error_of([&] { require_finite(d.eta_gauge, "eta_gauge"); }).code(), ErrorCode::non_finite);
}

TEST(Codec, StepReplyRoundTrips) {
  StepReply m;
  m.step = 3;
  m.flags = step_flag_ramp | step_flag_clamped;
  m.values = {0.04, 0.02, std::vector<double>(64, 0.25), std::vector<double>(64, -0.125), {0.01, 0.02}};
  const Bytes b = encode(m);
  EXPECT_EQ(b.size(), step_reply_size(64, 64, 2));
  const StepReply d = decode_step_reply(b);
  EXPECT_EQ(d.step, 3u);
  EXPECT_EQ(d.flags, m.flags);
  EXPECT_EQ(d.values.t, 0.04);
  EXPECT_EQ(d.values.eta_in, 0.02);
  EXPECT_EQ(d.values.u_in, m.values.u_in);
  EXPECT_EQ(d.values.u_out, m.values.u_out);
  EXPECT_EQ(d.values.eta_target, m.values.eta_target);
}

TEST(Codec, ControlErrorByeRoundTrip) {
  const Control c{{{"command", "swap_source"}, {"source", {{"kind", "airy"}}}, {"fade_time", 3.0}}};
  EXPECT_EQ(decode_control(encode(c)).body, c.body);
  const ControlReply r{{{"command", "status"}, {"ok", true}}};
  EXPECT_EQ(decode_control_reply(encode(r)).body, r.body);
  const ErrorMessage e{ErrorCode::step_out_of_order, "expected step 4"};
  const ErrorMessage de = decode_error(encode(e));
  EXPECT_EQ(de.code, ErrorCode::step_out_of_order);
  EXPECT_EQ(de.message, e.message);
  EXPECT_EQ(decode_bye(encode(Bye{"done"})).reason, "done");
  EXPECT_EQ(decode_bye({}).reason, "");
}

TEST(Codec, StepRequestWithWrongLengthIsRejected) {
  Bytes b = encode(StepRequest{0, 0.0, 0.01, {0.1, 0.2}, {}});
  b.pop_back();  // one byte short of the declared 2 gauges
  EXPECT_EQ(error_of([&] { decode_step_request(b); }).code(), ErrorCode::wrong_length);
  b.push_back(0);
  b.push_back(0);  // one byte too many
  EXPECT_EQ(error_of([&] { decode_step_request(b); }).code(), ErrorCode::wrong_length);
  EXPECT_EQ(error_of([&] { decode_step_request(Bytes(10)); }).code(), ErrorCode::wrong_length);
}

TEST(Codec, HugeArrayCountsAreRejectedBeforeAllocating) {
  Bytes b = encode(StepRequest{0, 0.0, 0.01, {}, {}});
  b[24] = 0xFF; b[25] = 0xFF; b[26] = 0xFF; b[27] = 0xFF;  // n_gauge = 2^32 - 1
  const auto e = error_of([&] { decode_step_request(b); });
  EXPECT_EQ(e.code(), ErrorCode::wrong_length);
  EXPECT_THAT(e.what(), HasSubstr("n_gauge"));
}

TEST(Codec, BadJsonIsBadPayload) {
  EXPECT_EQ(error_of([&] { decode_hello(text("{not json")); }).code(), ErrorCode::bad_payload);
  EXPECT_EQ(error_of([&] { decode_hello(text("[1,2]")); }).code(), ErrorCode::bad_payload);
}

TEST(Codec, HelloErrorsNameTheKey) {
  Hello m{1, "c", test_scene(), nullptr};
  nlohmann::json j = nlohmann::json::parse(encode(m));
  j["scene"].erase("depth");
  auto e = error_of([&] { decode_hello(text(j.dump())); });
  EXPECT_EQ(e.code(), ErrorCode::bad_payload);
  EXPECT_THAT(e.what(), HasSubstr("hello.scene.depth"));

  j = nlohmann::json::parse(encode(m));
  j["scene"]["inlet"]["z"][2] = "high";
  e = error_of([&] { decode_hello(text(j.dump())); });
  EXPECT_THAT(e.what(), HasSubstr("hello.scene.inlet.z[2]"));

  j = nlohmann::json::parse(encode(m));
  j["scene"]["deph"] = 0.4;
  e = error_of([&] { decode_hello(text(j.dump())); });
  EXPECT_THAT(e.what(), HasSubstr("hello.scene.deph: unknown key"));
}

TEST(Codec, DeeplyNestedJsonIsRejectedBeforeParsing) {
  // 150,000 nested objects in a hello's source once overflowed the stack when copied.
  std::string deep = R"({"protocol_version":1,"client_name":"c","source":)";
  for (int i = 0; i < 150000; ++i) deep += R"({"a":)";
  deep += "1";
  for (int i = 0; i < 150000; ++i) deep += "}";
  deep += "}";
  const auto e = error_of([&] { decode_hello(text(deep)); });
  EXPECT_EQ(e.code(), ErrorCode::bad_payload);
  EXPECT_THAT(e.what(), HasSubstr("nested deeper"));
  // Brackets inside strings do not count, nor does an escaped quote end the string.
  const std::string inside = std::string(60, '[') + "\\\"" + "{{{{";  // JSON: 60 x [, \", 4 x {
  EXPECT_EQ(decode_bye(text("{\"reason\":\"" + inside + "\"}")).reason,
            std::string(60, '[') + "\"{{{{");
}

TEST(Codec, UnknownControlCommandIsRejected) {
  const auto e = error_of([&] { decode_control(text(R"({"command":"reboot"})")); });
  EXPECT_EQ(e.code(), ErrorCode::bad_payload);
  EXPECT_THAT(e.what(), HasSubstr("reboot"));
}

TEST(Scene, ValidSceneIsAccepted) { EXPECT_NO_THROW(validate_scene(test_scene())); }

TEST(Scene, ImpossibleScenesAreRejectedWithTheKey) {
  auto expect_bad = [](Scene s, const char* key) {
    const auto e = error_of([&] { validate_scene(s); });
    EXPECT_EQ(e.code(), ErrorCode::bad_scene);
    EXPECT_THAT(e.what(), HasSubstr(key));
  };
  Scene s = test_scene();
  s.depth = -1.0;
  expect_bad(s, "depth");
  s = test_scene();
  s.dt_coupling = 0.0;
  expect_bad(s, "dt_coupling");
  s = test_scene();
  s.inlet.z = {-0.5};  // below the bed
  expect_bad(s, "inlet.z[0]");
  s = test_scene();
  s.outlet.z = {-0.1, -0.2};  // not increasing
  expect_bad(s, "outlet.z[1]");
  s = test_scene();
  s.inlet.z.clear();
  expect_bad(s, "inlet.z");
  s = test_scene();
  s.gauge_x[1] = std::numeric_limits<double>::infinity();
  expect_bad(s, "gauge_x[1]");
  s = test_scene();
  s.dp = 1.0;
  expect_bad(s, "dp");
  s = test_scene();  // two_way_x spans 2 m: both relaxation ends must fit in it
  s.two_way = TwoWaySettings{1.5, 0.0, 0.0};
  expect_bad(s, "two_way.relax_width");
  s.two_way = TwoWaySettings{0.5, 0.0, 0.0};
  s.two_way_x = {1.0, 3.0, 2.0};
  expect_bad(s, "strictly increasing");
  s.two_way_x = {1.0};
  expect_bad(s, "at least 2");
  s = test_scene();
  s.two_way = TwoWaySettings{0.5, 2.0, 1.0};
  expect_bad(s, "two_way.mask");
}

TEST(Codec, TwoWaySettingsRoundTrip) {
  Hello m{1, "c", test_scene(), nullptr};
  m.scene.two_way = TwoWaySettings{0.5, 1.4, 1.9};
  const Hello d = decode_hello(encode(m));
  ASSERT_TRUE(d.scene.two_way.has_value());
  EXPECT_EQ(d.scene.two_way->relax_width, 0.5);
  EXPECT_EQ(d.scene.two_way->mask_begin, 1.4);
  EXPECT_EQ(d.scene.two_way->mask_end, 1.9);
  EXPECT_NO_THROW(validate_scene(d.scene));
  EXPECT_FALSE(decode_hello(encode(Hello{1, "c", test_scene(), nullptr})).scene.two_way.has_value());
}

}  // namespace
}  // namespace wavebroker::protocol
