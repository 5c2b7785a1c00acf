// Codec: every message round-trips exactly; malformed payloads fail with the right code and a
// message that names the field.

#include <algorithm>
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
  Hello m{kProtocolVersion, "dualsphysics-adapter", test_scene(), {{"kind", "airy"}, {"H", 0.1}, {"T", 1.2}}};
  const Hello d = decode_hello(encode(m));
  EXPECT_EQ(d.protocol_version, kProtocolVersion);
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
  Hello m{kProtocolVersion, "c", test_scene(), nullptr};
  EXPECT_TRUE(decode_hello(encode(m)).source.is_null());
}

TEST(Codec, WelcomeRoundTrips) {
  Welcome m;
  m.session_id = 42;
  m.protocol_version = kProtocolVersion;
  m.broker = "wavebroker 0.2.0";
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
  // Code 0 is no error: an error frame that carries it is malformed.
  const std::string zero = R"({"code":0,"message":"fine"})";
  const Bytes zero_payload(zero.begin(), zero.end());
  EXPECT_THAT(error_of([&] { decode_error(zero_payload); }).what(), HasSubstr("error.code: expected 1-65535"));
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
  const auto bad = [](const std::string& payload, const char* says) {
    const auto e = error_of([&] { decode_hello(text(payload)); });
    EXPECT_EQ(e.code(), ErrorCode::bad_payload) << payload;
    EXPECT_THAT(e.what(), HasSubstr(says)) << payload;
  };
  bad("{not json", "hello: payload is not valid JSON (at byte 3)");  // nlohmann's count
  bad(R"({"protocol_version": 2} x)", "not valid JSON (at byte");           // something after it
  bad("{\"client_name\": \"\xff\"}", "not valid JSON");                    // not UTF-8
  bad(R"({"protocol_version": 1e400})", "not valid JSON");                  // beyond a double
  bad("[1,2]", "payload must be a JSON object");
  bad("\"text\"", "payload must be a JSON object");
  // White space around the object is JSON's own: accepted.
  EXPECT_EQ(decode_bye(text(" \n{\"reason\": \"x\"}\t ")).reason, "x");
}

TEST(Codec, ByteOrderMarkIsRefused) {
  const std::string bom = "\xEF\xBB\xBF";
  const auto e = error_of([&] { decode_bye(text(bom + R"({"reason":"x"})")); });
  EXPECT_EQ(e.code(), ErrorCode::bad_payload);
  EXPECT_THAT(e.what(), HasSubstr("bye: the payload starts with a UTF-8 byte-order mark"));
  EXPECT_EQ(error_of([&] { decode_control(text(bom + R"({"command":"status"})")); }).code(),
            ErrorCode::bad_payload);
}

TEST(Codec, DuplicateKeysAreRefusedAndNamed) {
  Hello m{kProtocolVersion, "c", test_scene(), nullptr};
  const Bytes bytes = encode(m);
  std::string hello(bytes.begin(), bytes.end());
  hello.insert(hello.find("\"depth\""), "\"depth\":0.5,");  // in the scene, twice
  const auto e = error_of([&] { decode_hello(text(hello)); });
  EXPECT_EQ(e.code(), ErrorCode::bad_payload);
  EXPECT_THAT(e.what(), HasSubstr("hello: the key \"depth\" appears twice in one object"));
  // The same key in two different objects is fine.
  EXPECT_EQ(decode_control(text(R"({"command":"swap_source","source":{"command":1}})")).body["source"]["command"], 1);
  EXPECT_EQ(error_of([&] { decode_control(text(R"({"command":"status","command":"status"})")); }).code(),
            ErrorCode::bad_payload);
}

TEST(Codec, IntegerFieldsTakeOnlyIntegerLiterals) {
  for (const char* v : {"2.0", "2e0", "-2", "\"2\"", "18446744073709551616"}) {
    const std::string hello = std::string(R"({"protocol_version":)") + v + "}";
    const auto e = error_of([&] { decode_hello(text(hello)); });
    EXPECT_EQ(e.code(), ErrorCode::bad_payload) << v;
    EXPECT_THAT(e.what(), HasSubstr("hello.protocol_version")) << v;
  }
  for (const char* v : {"1.5", "-1", "\"3\"", "true"}) {
    const std::string control = std::string(R"({"command":"status","session":)") + v + "}";
    const auto e = error_of([&] { decode_control(text(control)); });
    EXPECT_EQ(e.code(), ErrorCode::bad_payload) << v;
    EXPECT_THAT(e.what(), HasSubstr("control.session: expected a non-negative integer")) << v;
  }
  EXPECT_EQ(decode_control(text(R"({"command":"status","session":18446744073709551615})")).body["session"],
            18446744073709551615ull);
}

TEST(Codec, HelloVersionIsReadFirst) {
  // A version-1 hello (an object absorption, keys that left) is refused for its version, not its keys.
  const auto e = error_of([&] {
    decode_hello(text(R"({"protocol_version":1,"client_name":"old","scene":{"absorption":{}}})"));
  });
  EXPECT_EQ(e.code(), ErrorCode::unsupported_version);
  EXPECT_THAT(e.what(), HasSubstr("hello.protocol_version 1 not supported (this broker speaks version 2)"));
}

TEST(Codec, ClientNameIsAtMost256BytesOfUtf8) {
  Hello m{kProtocolVersion, "", test_scene(), nullptr};
  std::string e_acute;
  for (int i = 0; i < 128; ++i) e_acute += "\xC3\xA9";  // 128 characters, 256 bytes
  m.client_name = e_acute;
  EXPECT_EQ(decode_hello(encode(m)).client_name, e_acute);
  m.client_name = std::string(256, 'a');
  EXPECT_EQ(decode_hello(encode(m)).client_name.size(), 256u);
  m.client_name = e_acute + "a";  // 129 characters, 257 bytes
  const auto e = error_of([&] { decode_hello(encode(m)); });
  EXPECT_EQ(e.code(), ErrorCode::bad_payload);
  EXPECT_THAT(e.what(), HasSubstr("hello.client_name: 257 bytes, at most 256 bytes of UTF-8 allowed"));
}

TEST(Codec, WelcomeIgnoresUnknownKeysAndCarriesThePeriod) {
  Welcome m;
  m.session_id = 3;
  m.protocol_version = kProtocolVersion;
  m.broker = "b";
  m.source = {{"kind", "airy"}};
  m.initial = {0.0, 0.0, {0.1}, {0.2}, {}};
  EXPECT_FALSE(decode_welcome(encode(m)).period);  // absent for a source without one
  m.period = 1.2;
  nlohmann::json j = nlohmann::json::parse(encode(m));
  EXPECT_EQ(j["period"], 1.2);
  j["added_later"] = {1, 2, 3};
  j["initial"]["also_later"] = true;
  const Welcome d = decode_welcome(text(j.dump()));
  EXPECT_EQ(d.period, 1.2);
  EXPECT_EQ(d.initial.u_out, std::vector<double>{0.2});
}

TEST(Codec, HelloErrorsNameTheKey) {
  Hello m{kProtocolVersion, "c", test_scene(), nullptr};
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
  std::string deep = R"({"protocol_version":2,"client_name":"c","source":)";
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
  EXPECT_THAT(e.what(), HasSubstr("unknown command \"reboot\""));
}

TEST(Codec, ControlKeysAndTypesAreChecked) {
  const auto bad = [](const char* payload, const char* says) {
    const auto e = error_of([&] { decode_control(text(payload)); });
    EXPECT_EQ(e.code(), ErrorCode::bad_payload) << payload;
    EXPECT_THAT(e.what(), HasSubstr(says)) << payload;
  };
  bad(R"({"command":"status","verbose":true})", "control.verbose: unknown key");
  bad(R"({"command":"shutdown","session":1})", "control.session: unknown key");
  bad(R"({"command":"status","fade_time":1})", "control.fade_time: unknown key");
  bad(R"({"command":"swap_source"})", "control.source: missing required key");
  bad(R"({"command":"swap_source","source":"airy"})", "control.source: expected an object");
  bad(R"({"command":"swap_source","source":{},"fade_time":"2 s"})", "control.fade_time: expected a number");
  bad(R"({"command":3})", "control.command: expected a string");
  bad(R"({"session":1})", "control.command: missing required key");
  EXPECT_NO_THROW(decode_control(text(R"({"command":"swap_source","source":{},"fade_time":1,"session":2})")));
  EXPECT_NO_THROW(decode_control(text(R"({"command":"status","session":0})")));
  EXPECT_NO_THROW(decode_control(text(R"({"command":"shutdown"})")));
}

TEST(Codec, EchoedInputIsAShortEscapedExcerpt) {
  const std::string long_command(100000, 'x');
  auto e = error_of([&] { decode_control(text(R"({"command":")" + long_command + "\"}")); });
  EXPECT_LT(std::string(e.what()).size(), 300u);
  EXPECT_THAT(e.what(), HasSubstr("\"" + std::string(64, 'x') + "\"..."));
  // An unknown key with control or non-ASCII bytes: escaped, so the message stays printable.
  e = error_of([&] { decode_control(text("{\"command\":\"status\",\"a\\nb\xC3\xA9\":1}")); });
  EXPECT_THAT(e.what(), HasSubstr("control.\"a\\x0ab\\xc3\\xa9\": unknown key"));
  const std::string long_key(5000, 'k');
  e = error_of([&] { decode_control(text("{\"command\":\"status\",\"" + long_key + "\":1}")); });
  EXPECT_LT(std::string(e.what()).size(), 300u);
}

TEST(Codec, ByeReasonIsAtMost256BytesAndTheOnlyKey) {
  EXPECT_EQ(decode_bye(encode(Bye{std::string(256, 'r')})).reason.size(), 256u);
  EXPECT_EQ(error_of([&] { decode_bye(encode(Bye{std::string(257, 'r')})); }).code(), ErrorCode::bad_payload);
  EXPECT_EQ(error_of([&] { decode_bye(text(R"({"reason":"done","why":"x"})")); }).code(), ErrorCode::bad_payload);
}

TEST(Codec, ErrorMessagesAreCutAt4096BytesOnACharacter) {
  std::string long_text(4095, 'a');
  long_text += "\xC3\xA9\xC3\xA9";  // the cut would fall inside the first e-acute
  const ErrorMessage d = decode_error(encode(ErrorMessage{ErrorCode::internal, long_text}));
  EXPECT_EQ(d.message, std::string(4095, 'a'));
  EXPECT_EQ(d.code, ErrorCode::internal);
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
  expect_bad(s, "gauge_x[1] = inf m");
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

TEST(Scene, RangesAreCheckedAtTheirEdges) {
  // Each number at both ends of its range is accepted, just past either end refused by name.
  struct Case {
    const char* key;
    double Scene::*field;
    double lo, hi;
  };
  for (const Case& c : {Case{"g", &Scene::g, 0.1, 100.0}, Case{"depth", &Scene::depth, 1e-3, 1e4},
                        Case{"dt_coupling", &Scene::dt_coupling, 1e-6, 10.0},
                        Case{"t_start", &Scene::t_start, -1e6, 1e6}}) {
    for (double v : {c.lo, c.hi}) {
      Scene s = test_scene();
      s.*c.field = v;
      if (c.field == &Scene::depth) s.dp = std::min(s.dp, v), s.inlet.z = {0.0}, s.outlet.z = {0.0};
      EXPECT_NO_THROW(validate_scene(s)) << c.key << " = " << v;
    }
    for (double v : {std::nextafter(c.lo, -1e300), std::nextafter(c.hi, 1e300)}) {
      Scene s = test_scene();
      s.*c.field = v;
      const auto e = error_of([&] { validate_scene(s); });
      EXPECT_EQ(e.code(), ErrorCode::bad_scene);
      EXPECT_THAT(e.what(), HasSubstr(std::string("hello.scene.") + c.key + " = ")) << v;
    }
  }
  Scene s = test_scene();
  s.t_start = 1e300;  // every step would repeat one time
  EXPECT_THAT(error_of([&] { validate_scene(s); }).what(),
              HasSubstr("hello.scene.t_start = 1e+300 s lies outside [-1e+06, 1e+06] s"));
  s = test_scene();
  s.dp = s.depth;  // dp up to the depth itself
  EXPECT_NO_THROW(validate_scene(s));
  s.dp = 1e-6;
  EXPECT_NO_THROW(validate_scene(s));
  s.dp = 9.99e-7;
  EXPECT_THAT(error_of([&] { validate_scene(s); }).what(), HasSubstr("hello.scene.dp = 9.99e-07 m"));
  for (double x : {-1e6, 1e6}) {
    s = test_scene();
    s.gauge_x[0] = s.two_way_x[0] = x;
    s.inlet.x = x;
    s.two_way_x = {x, x + (x < 0 ? 1.0 : -1.0)};
    std::sort(s.two_way_x.begin(), s.two_way_x.end());
    EXPECT_NO_THROW(validate_scene(s)) << x;
  }
  s = test_scene();
  s.outlet.x = std::nextafter(1e6, 2e6);
  EXPECT_THAT(error_of([&] { validate_scene(s); }).what(), HasSubstr("hello.scene.outlet.x = "));
  s = test_scene();
  s.two_way_x[2] = -1.5e6;
  EXPECT_THAT(error_of([&] { validate_scene(s); }).what(), HasSubstr("hello.scene.two_way_x[2] = -1500000 m lies outside [-1e+06, 1e+06] m"));
  s = test_scene();
  s.inlet.z = {-0.4, 0.4};  // the ends of [-depth, +depth] are levels
  EXPECT_NO_THROW(validate_scene(s));
  s = test_scene();
  s.outlet.x = s.inlet.x;
  EXPECT_THAT(error_of([&] { validate_scene(s); }).what(), HasSubstr("hello.scene.outlet.x equals inlet.x"));
}

TEST(Scene, SizeLimitIsCheckedAtHello) {
  Scene s = test_scene();
  s.absorption = false;
  s.gauge_x.clear();
  s.inlet.z.clear();
  s.outlet.z.clear();
  for (int i = 0; i < 20000; ++i) s.inlet.z.push_back(-0.4 + 0.8 * i / 20000.0);
  s.outlet.z = s.inlet.z;  // 40 000 values: the largest scene
  EXPECT_NO_THROW(validate_scene(s));
  s.gauge_x = {1.0};  // one more
  const auto e = error_of([&] { validate_scene(s); });
  EXPECT_EQ(e.code(), ErrorCode::bad_scene);
  EXPECT_THAT(e.what(), HasSubstr("inlet.z, outlet.z and gauge_x hold 40001 values together, at most 40000"));
  // ... and such a scene's hello still decodes (the limit is the scene's, not the JSON's).
  EXPECT_EQ(decode_hello(encode(Hello{kProtocolVersion, "c", s, nullptr})).scene.inlet.z.size(), 20000u);
  s = test_scene();
  s.two_way_x.resize(kMaxTwoWay + 1);
  for (std::size_t i = 0; i < s.two_way_x.size(); ++i) s.two_way_x[i] = 1e-3 * static_cast<double>(i);
  EXPECT_THAT(error_of([&] { validate_scene(s); }).what(), HasSubstr("hello.scene.two_way_x has 65537 entries"));
}

// PROTOCOL.md §6.4: the largest welcome the limits allow (40 000 values of the longest JSON number,
// the largest description, the longest integers) fits the 1 MiB frame, by the figure the text gives.
TEST(Codec, LargestWelcomeFitsTheFrameLimit) {
  const double longest = -2.2250738585072014e-308;  // 24 characters of JSON
  ASSERT_EQ(nlohmann::json(longest).dump().size(), 24u);
  Welcome m;
  m.protocol_version = kProtocolVersion;
  m.session_id = std::numeric_limits<std::uint64_t>::max();
  m.broker = "wavebroker 0.2.0";
  m.period = longest;
  m.initial = {longest, longest, std::vector<double>(13334, longest), std::vector<double>(13333, longest),
               std::vector<double>(13333, longest)};
  m.source = {{"kind", "x"}, {"pad", ""}};
  const std::size_t bare = m.source.dump().size();
  m.source["pad"] = std::string(kMaxDescription - bare, 'p');
  ASSERT_EQ(m.source.dump().size(), kMaxDescription);
  const std::size_t size = encode(m).size();
  EXPECT_EQ(size, 1033005u);  // the figure in PROTOCOL.md §6.4
  EXPECT_LE(size, kDefaultMaxPayload);
  EXPECT_EQ(step_reply_size(13334, 13333, 13333), 320040u);
  EXPECT_EQ(step_request_size(39998, kMaxTwoWay), 844304u);
  EXPECT_LE(step_request_size(39998, kMaxTwoWay), kDefaultMaxPayload);
}

TEST(Codec, TwoWaySettingsRoundTrip) {
  Hello m{kProtocolVersion, "c", test_scene(), nullptr};
  m.scene.two_way = TwoWaySettings{0.5, 1.4, 1.9};
  const Hello d = decode_hello(encode(m));
  ASSERT_TRUE(d.scene.two_way.has_value());
  EXPECT_EQ(d.scene.two_way->relax_width, 0.5);
  EXPECT_EQ(d.scene.two_way->mask_begin, 1.4);
  EXPECT_EQ(d.scene.two_way->mask_end, 1.9);
  EXPECT_NO_THROW(validate_scene(d.scene));
  EXPECT_FALSE(decode_hello(encode(Hello{kProtocolVersion, "c", test_scene(), nullptr})).scene.two_way.has_value());
}

}  // namespace
}  // namespace wavebroker::protocol
