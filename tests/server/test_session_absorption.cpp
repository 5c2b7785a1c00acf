// Active absorption and accuracy checks through SessionLogic: hello.scene.absorption changes u
// by eqs. 15-16 and sets the flag, an old-style hello is served exactly as before, bad settings
// are rejected with the key's path, and the record holds the corrections and the checks.

#include <cmath>
#include <filesystem>
#include <limits>

#include <H5Cpp.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "server/active_absorption.hpp"
#include "server/recorder.hpp"
#include "support/frames.hpp"
#include "wave_sources/linear_wave.hpp"

namespace wavebroker::server {
namespace {

using namespace testing_support;
using protocol::ErrorCode;
using protocol::MessageType;
using ::testing::HasSubstr;

const double kC = std::sqrt(9.81 / 0.4);  // sqrt(g/d) of flume()
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SessionConfig config(Recorder* recorder = nullptr) {
  SessionConfig c;
  c.default_source = airy();
  c.recorder = recorder;
  return c;
}

protocol::Scene absorbing_flume(protocol::AbsorptionSettings a = {}) {
  protocol::Scene s = flume();
  s.absorption = a;
  return s;
}

/// One session driven with eta_gauge = (what the source gave at t) + offset.
struct Driver {
  SessionLogic logic;
  protocol::Scene scene;
  std::vector<double> target;  ///< eta_target at the next request's t
  std::uint64_t k = 0;

  Driver(protocol::Scene s, SessionConfig c = config(), std::uint64_t id = 1)
      : logic(id, std::move(c)), scene(std::move(s)) {
    const Reply r = only_frame(feed(logic, hello(scene, airy())));
    EXPECT_EQ(r.type, MessageType::welcome);
    target = protocol::decode_welcome(r.payload).initial.eta_target;
  }
  protocol::StepRequest request(std::vector<double> eta) const {
    return {k, scene.t_start + static_cast<double>(k) * scene.dt_coupling, scene.dt_coupling,
            std::move(eta), {}};
  }
  protocol::StepReply step(double offset_in, double offset_out) {
    return step_with({target[0] + offset_in, target[1] + offset_out});
  }
  protocol::StepReply step_with(std::vector<double> eta) {
    const Reply r = only_frame(feed(logic, request(std::move(eta))));
    EXPECT_EQ(r.type, MessageType::step_reply);
    const auto reply = protocol::decode_step_reply(r.payload);
    target = reply.values.eta_target;
    ++k;
    return reply;
  }
};

/// A hello whose scene JSON gets `absorption` as given (for malformed settings).
Outcome raw_hello(SessionLogic& logic, const nlohmann::json& absorption) {
  const protocol::Bytes plain = protocol::encode(hello(flume()));
  nlohmann::json j = nlohmann::json::parse(plain.begin(), plain.end());
  j["scene"]["absorption"] = absorption;
  const std::string text = j.dump();
  const protocol::Bytes f =
      protocol::encode_frame(MessageType::hello, protocol::Bytes(text.begin(), text.end()));
  const auto view = protocol::next_frame(f);
  return logic.on_frame(view->header, view->payload);
}

std::string error_of(const Outcome& o, ErrorCode code) {
  const Reply r = only_frame(o);
  EXPECT_EQ(r.type, MessageType::error);
  const auto e = protocol::decode_error(r.payload);
  EXPECT_EQ(e.code, code) << e.message;
  return e.message;
}

TEST(SessionAbsorption, OldStyleHelloIsServedExactlyAsBefore) {
  const protocol::Bytes bytes = protocol::encode(hello(flume()));
  const std::string text(bytes.begin(), bytes.end());
  EXPECT_EQ(text.find("absorption"), std::string::npos);  // the encoder adds nothing new
  Driver d(flume());
  waves::LinearWave reference({0.1, 1.2, 0.4, 9.81, 0.0, 1, 0.0});
  for (int n = 0; n < 200; ++n) {
    const auto r = d.step(0.01, 0.02);  // far off target: nothing may react
    EXPECT_EQ(r.flags & protocol::step_flag_absorption, 0u);
    EXPECT_DOUBLE_EQ(r.values.u_in[0], reference.u(0.0, d.scene.inlet.z[0], r.values.t));
    EXPECT_DOUBLE_EQ(r.values.u_out[2], reference.u(2.4, d.scene.outlet.z[2], r.values.t));
  }
  // A NaN reading is still a protocol error without absorption.
  auto req = d.request({kNaN, 0.0});
  EXPECT_THAT(error_of(feed(d.logic, req), ErrorCode::non_finite), HasSubstr("eta_gauge[0]"));
}

TEST(SessionAbsorption, CorrectsUByEqs15And16AndSetsTheFlag) {
  Driver plain(flume()), absorbing(absorbing_flume());
  for (int n = 0; n < 50; ++n) {
    const auto p = plain.step(0.01, 0.02);
    const auto a = absorbing.step(0.01, 0.02);
    EXPECT_EQ(a.flags, p.flags | protocol::step_flag_absorption);
    EXPECT_EQ(a.values.eta_in, p.values.eta_in);
    EXPECT_EQ(a.values.eta_target, p.values.eta_target);
    for (std::size_t i = 0; i < p.values.u_in.size(); ++i) {
      EXPECT_NEAR(a.values.u_in[i], p.values.u_in[i] - 0.01 * kC, 1e-12);  // eq. 15
    }
    for (std::size_t i = 0; i < p.values.u_out.size(); ++i) {
      EXPECT_NEAR(a.values.u_out[i], p.values.u_out[i] + 0.02 * kC, 1e-12);  // eq. 16
    }
  }
}

TEST(SessionAbsorption, PistonGainComesFromTheSourcesPeriod) {
  protocol::AbsorptionSettings a;
  a.gain = protocol::AbsorptionGain::piston;
  Driver plain(flume()), absorbing(absorbing_flume(a));
  // airy(): T = 1.2 s in d = 0.4 m: G = omega (sinh 2kd + 2kd) / (4 sinh^2 kd) = 4.22343 1/s
  EXPECT_NEAR(absorbing.logic.local_control({{"command", "status"}})["absorption"]["gain_per_s"]
                  .get<double>(),
              4.22343, 1e-5);
  for (int n = 0; n < 20; ++n) {
    const auto p = plain.step(0.01, 0.02);
    const auto r = absorbing.step(0.01, 0.02);
    EXPECT_NEAR(r.values.u_in[0], p.values.u_in[0] - 0.01 * 4.22343, 1e-6);   // eq. 15
    EXPECT_NEAR(r.values.u_out[0], p.values.u_out[0] + 0.02 * 4.22343, 1e-6);  // eq. 16
  }
}

TEST(SessionAbsorption, LinearGainShapesTheCorrectionByTheScenesLevels) {
  protocol::AbsorptionSettings a;
  a.gain = protocol::AbsorptionGain::linear;
  Driver plain(flume()), absorbing(absorbing_flume(a));
  const double omega = 2.0 * std::acos(-1.0) / 1.2, d = absorbing.scene.depth;
  for (int n = 0; n < 20; ++n) {
    const auto p = plain.step(0.01, 0.02);
    const auto r = absorbing.step(0.01, 0.02);
    for (std::size_t i = 0; i < p.values.u_out.size(); ++i) {  // eq. 16 with G(z) at each level
      const double g_z = linear_absorption_gain(omega, d, 9.81, absorbing.scene.outlet.z[i]);
      EXPECT_NEAR(r.values.u_out[i], p.values.u_out[i] + 0.02 * g_z, 1e-12);
    }
    for (std::size_t i = 0; i < p.values.u_in.size(); ++i) {  // eq. 15
      const double g_z = linear_absorption_gain(omega, d, 9.81, absorbing.scene.inlet.z[i]);
      EXPECT_NEAR(r.values.u_in[i], p.values.u_in[i] - 0.01 * g_z, 1e-12);
    }
  }
}

TEST(SessionAbsorption, OnTargetGaugesLeaveUAsTheSourceGivesIt) {
  Driver plain(flume()), absorbing(absorbing_flume());
  for (int n = 0; n < 20; ++n) {
    const auto p = plain.step(0.0, 0.0);
    const auto a = absorbing.step(0.0, 0.0);
    EXPECT_EQ(a.values.u_in, p.values.u_in);  // e = 0 exactly: eta_AWAS is taken at t
    EXPECT_EQ(a.values.u_out, p.values.u_out);
  }
}

TEST(SessionAbsorption, NaNReadingIsSkippedInfinityIsRejected) {
  Driver plain(flume()), absorbing(absorbing_flume());
  const auto p = plain.step(0.0, 0.0);
  const auto a = absorbing.step_with({kNaN, kNaN});
  EXPECT_EQ(a.flags & protocol::step_flag_absorption, 0u);
  EXPECT_EQ(a.values.u_in, p.values.u_in);
  EXPECT_EQ(a.values.u_out, p.values.u_out);
  const auto status = absorbing.logic.local_control({{"command", "status"}});
  EXPECT_EQ(status["absorption"]["skipped_non_finite"], 2);
  auto req = absorbing.request({std::numeric_limits<double>::infinity(), 0.0});
  EXPECT_THAT(error_of(feed(absorbing.logic, req), ErrorCode::non_finite),
              HasSubstr("eta_gauge[0] is inf"));
}

TEST(SessionAbsorption, StartTimeHoldsTheCorrectionBack) {
  protocol::AbsorptionSettings s;
  s.start_time = 0.045;
  Driver d(absorbing_flume(s));
  for (int n = 0; n < 10; ++n) {
    const auto r = d.step(0.01, 0.0);
    // the request of step n is measured at t = 0.01 n
    EXPECT_EQ((r.flags & protocol::step_flag_absorption) != 0, n >= 5) << n;
  }
}

TEST(SessionAbsorption, BadSettingsAreRejectedWithTheirKey) {
  {
    SessionLogic logic(1, config());
    EXPECT_THAT(error_of(raw_hello(logic, {{"filter_time", -1.0}}), ErrorCode::bad_scene),
                HasSubstr("hello.scene.absorption.filter_time"));
  }
  {
    SessionLogic logic(1, config());
    EXPECT_THAT(error_of(raw_hello(logic, {{"gain", "steep"}}), ErrorCode::bad_payload),
                HasSubstr("hello.scene.absorption.gain"));
  }
  {
    SessionLogic logic(1, config());
    EXPECT_THAT(error_of(raw_hello(logic, {{"gain", -1.0}}), ErrorCode::bad_scene),
                HasSubstr("hello.scene.absorption.gain"));
  }
  {
    SessionLogic logic(1, config());
    EXPECT_THAT(error_of(raw_hello(logic, {{"delay", -0.1}}), ErrorCode::bad_scene),
                HasSubstr("hello.scene.absorption.delay"));
  }
  {
    SessionLogic logic(1, config());
    EXPECT_THAT(error_of(raw_hello(logic, {{"delay", "late"}}), ErrorCode::bad_payload),
                HasSubstr("hello.scene.absorption.delay"));
  }
  {
    SessionLogic logic(1, config());
    EXPECT_THAT(error_of(raw_hello(logic, {{"delay", {{"outlet", -1.0}}}}), ErrorCode::bad_scene),
                HasSubstr("hello.scene.absorption.delay"));
  }
  {
    SessionLogic logic(1, config());
    EXPECT_THAT(error_of(raw_hello(logic, {{"delay", {{"out", 0.1}}}}), ErrorCode::bad_payload),
                HasSubstr("hello.scene.absorption.delay.out"));
  }
  {
    SessionLogic logic(1, config());
    EXPECT_THAT(error_of(raw_hello(logic, {{"gains", 2}}), ErrorCode::bad_payload),
                HasSubstr("hello.scene.absorption.gains"));
  }
  {
    SessionLogic logic(1, config());
    EXPECT_THAT(error_of(raw_hello(logic, {{"inlet", "yes"}}), ErrorCode::bad_payload),
                HasSubstr("hello.scene.absorption.inlet"));
  }
  {
    SessionLogic logic(1, config());
    EXPECT_THAT(error_of(raw_hello(logic, 3), ErrorCode::bad_payload),
                HasSubstr("hello.scene.absorption"));
  }
  {
    SessionLogic logic(1, config());
    protocol::Scene s = absorbing_flume();
    s.gauge_x.resize(1);
    EXPECT_THAT(error_of(feed(logic, hello(s)), ErrorCode::bad_scene),
                HasSubstr("hello.scene.absorption.outlet needs"));
  }
  {
    SessionLogic logic(1, config());  // inlet only: one gauge is enough
    protocol::AbsorptionSettings a;
    a.outlet = false;
    protocol::Scene s = absorbing_flume(a);
    s.gauge_x.resize(1);
    EXPECT_EQ(only_frame(feed(logic, hello(s))).type, MessageType::welcome);
  }
}

TEST(SessionAbsorption, HelloSettingsRoundTripThroughTheCodec) {
  protocol::AbsorptionSettings a;
  a.outlet = false;
  a.filter_time = 0.25;
  a.start_time = 2.5;
  const auto h = protocol::decode_hello(protocol::encode(hello(absorbing_flume(a))));
  ASSERT_TRUE(h.scene.absorption);
  EXPECT_TRUE(h.scene.absorption->inlet);
  EXPECT_FALSE(h.scene.absorption->outlet);
  EXPECT_EQ(h.scene.absorption->filter_time, 0.25);
  EXPECT_EQ(h.scene.absorption->start_time, 2.5);
  EXPECT_EQ(h.scene.absorption->gain, protocol::AbsorptionGain::shallow_water);
  a.gain = protocol::AbsorptionGain::piston;
  EXPECT_EQ(protocol::decode_hello(protocol::encode(hello(absorbing_flume(a))))
                .scene.absorption->gain,
            protocol::AbsorptionGain::piston);
  a.gain = protocol::AbsorptionGain::linear;
  EXPECT_EQ(protocol::decode_hello(protocol::encode(hello(absorbing_flume(a))))
                .scene.absorption->gain,
            protocol::AbsorptionGain::linear);
  a.gain = protocol::AbsorptionGain::given;
  a.gain_value = 3.25;
  const auto g = protocol::decode_hello(protocol::encode(hello(absorbing_flume(a))));
  EXPECT_EQ(g.scene.absorption->gain, protocol::AbsorptionGain::given);
  EXPECT_EQ(g.scene.absorption->gain_value, 3.25);
  EXPECT_EQ(g.scene.absorption->delay, (std::array<double, 2>{0.0, 0.0}));
  EXPECT_EQ(g.scene.absorption->delay_travel_time, (std::array<bool, 2>{false, false}));
  const auto round_trip = [&] {
    return *protocol::decode_hello(protocol::encode(hello(absorbing_flume(a)))).scene.absorption;
  };
  a.delay = {0.07, 0.07};  // one number for both
  EXPECT_EQ(round_trip().delay, a.delay);
  a.delay = {0.0, 0.02};   // {"inlet": 0, "outlet": 0.02}
  EXPECT_EQ(round_trip().delay, a.delay);
  a.delay_travel_time = {false, true};
  EXPECT_EQ(round_trip().delay_travel_time, a.delay_travel_time);
  EXPECT_EQ(round_trip().delay[0], 0.0);
  const auto d = protocol::decode_hello(protocol::encode(hello(absorbing_flume())));
  ASSERT_TRUE(d.scene.absorption);
  EXPECT_FALSE(d.scene.absorption->start_time);
  EXPECT_FALSE(protocol::decode_hello(protocol::encode(hello(flume()))).scene.absorption);
}

TEST(SessionAbsorption, BrokerDefaultAppliesToHellosWithoutTheKey) {
  SessionConfig c = config();
  c.default_absorption = protocol::AbsorptionSettings{};
  protocol::Scene one_gauge = flume();
  one_gauge.gauge_x.resize(1);  // the outlet has no gauge: only the inlet is corrected
  Driver d(one_gauge, c);
  const auto r = d.step_with({d.target[0] + 0.01});
  EXPECT_TRUE(r.flags & protocol::step_flag_absorption);
  const auto status = d.logic.local_control({{"command", "status"}});
  EXPECT_EQ(status["absorption"]["outlet"], false);
}

std::string temp_file(const char* name) {
  return (std::filesystem::temp_directory_path() /
          (std::string(name) + "_" + std::to_string(::getpid()) + ".h5")).string();
}

std::vector<double> read_doubles(const H5::H5File& f, const std::string& path) {
  H5::DataSet ds = f.openDataSet(path);
  std::vector<double> v(static_cast<std::size_t>(ds.getSpace().getSimpleExtentNpoints()));
  if (!v.empty()) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  return v;
}

TEST(SessionAbsorption, RecordHoldsTheCorrectionsAndTheChecks) {
  const std::string path = temp_file("wb_absorption_record");
  {
    Recorder rec(path);
    Driver a(absorbing_flume(), config(&rec), 1);
    Driver plain(flume(), config(&rec), 2);
    for (int n = 0; n < 500; ++n) {  // 5 s: four whole periods of T = 1.2 s and a partial one
      a.step(0.01, -0.02);
      plain.step(0.0, 0.0);
    }
    EXPECT_EQ(only_frame(feed(a.logic, protocol::Bye{"done"})).type, MessageType::bye);
    EXPECT_EQ(only_frame(feed(plain.logic, protocol::Bye{"done"})).type, MessageType::bye);
  }
  H5::H5File f(path, H5F_ACC_RDONLY);
  const auto du_in = read_doubles(f, "/session_000001/du_in");
  const auto du_out = read_doubles(f, "/session_000001/du_out");
  ASSERT_EQ(du_in.size(), 500u);
  ASSERT_EQ(du_out.size(), 500u);
  EXPECT_NEAR(du_in[123], -0.01 * kC, 1e-12);
  EXPECT_NEAR(du_out[123], -0.02 * kC, 1e-12);
  EXPECT_TRUE(f.openGroup("/session_000001").attrExists("absorption"));
  // u_in - du_in is the source's own velocity: the raw value can be recovered.
  const auto rms = read_doubles(f, "/session_000001/checks/rms_error");
  const auto t_begin = read_doubles(f, "/session_000001/checks/t_begin");
  ASSERT_EQ(t_begin.size(), 5u);  // four whole windows and the partial one closed at bye
  ASSERT_EQ(rms.size(), 10u);     // 5 windows x 2 gauges
  // Each gauge is checked from the wave's arrival (wave_arrival.hpp): WG_in one window after
  // the ramp, WG_out (2 m further) after the group-velocity travel time too (t = 3.27 s).
  EXPECT_TRUE(std::isnan(rms[0]));
  EXPECT_TRUE(std::isnan(rms[1]));
  EXPECT_TRUE(std::isnan(rms[3]));
  EXPECT_NEAR(rms[2], 0.01, 1e-12);
  EXPECT_NEAR(rms[7], 0.02, 1e-12);
  EXPECT_NEAR(t_begin[1], 1.2, 1e-9);
  double h = 0.0;
  f.openGroup("/session_000001/checks").openAttribute("h").read(H5::PredType::NATIVE_DOUBLE, &h);
  EXPECT_EQ(h, 0.02);  // 2 dp
  // The plain session: checks, but no absorption columns; a perfect match gives K_D = 1.
  EXPECT_FALSE(f.nameExists("/session_000002/du_in"));
  const auto k_d_plain = read_doubles(f, "/session_000002/checks/k_d");
  ASSERT_EQ(k_d_plain.size(), 10u);
  EXPECT_NEAR(k_d_plain[6], 1.0, 1e-12);
  EXPECT_NEAR(k_d_plain[7], 1.0, 1e-12);
  EXPECT_EQ(read_doubles(f, "/session_000002/checks/rms_error")[7], 0.0);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace wavebroker::server
