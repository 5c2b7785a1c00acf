// Active absorption and accuracy checks through SessionLogic: hello.scene.absorption (default
// true) changes u by eqs. 15-16 and sets the flag, false serves u exactly as the source gives
// it, a non-boolean or a scene without both gauges is refused with the key's path, and the record
// holds the corrections and the checks.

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

protocol::Scene absorbing_flume() { return flume(); }  // absorption is the default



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

TEST(SessionAbsorption, AbsorptionFalseServesUAsTheSourceGivesIt) {
  Driver d(plain_flume());
  waves::LinearWave reference({0.1, 1.2, 0.4, 9.81, 0.0, 1, 0.0});
  for (int n = 0; n < 200; ++n) {
    const auto r = d.step(0.01, 0.02);  // far off target: nothing may react
    EXPECT_EQ(r.flags & protocol::step_flag_absorption, 0u);
    EXPECT_DOUBLE_EQ(r.values.u_in[0], reference.u(0.0, d.scene.inlet.z[0], r.values.t));
    EXPECT_DOUBLE_EQ(r.values.u_out[2], reference.u(2.4, d.scene.outlet.z[2], r.values.t));
  }
  // A NaN reading (a dry gauge) is accepted without absorption too ([A4]) and changes nothing.
  const auto r = d.step_with({kNaN, kNaN});
  EXPECT_DOUBLE_EQ(r.values.u_in[0], reference.u(0.0, d.scene.inlet.z[0], r.values.t));
}

TEST(SessionAbsorption, CorrectsUByEqs15And16AndSetsTheFlag) {
  Driver plain(plain_flume()), absorbing(absorbing_flume());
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

TEST(SessionAbsorption, OnTargetGaugesLeaveUAsTheSourceGivesIt) {
  Driver plain(plain_flume()), absorbing(absorbing_flume());
  for (int n = 0; n < 20; ++n) {
    const auto p = plain.step(0.0, 0.0);
    const auto a = absorbing.step(0.0, 0.0);
    EXPECT_EQ(a.values.u_in, p.values.u_in);  // e = 0 exactly: eta_AWAS is taken at t
    EXPECT_EQ(a.values.u_out, p.values.u_out);
  }
}

TEST(SessionAbsorption, NaNReadingIsSkippedInfinityIsRejected) {
  Driver plain(plain_flume()), absorbing(absorbing_flume());
  const auto p = plain.step(0.0, 0.0);
  const auto a = absorbing.step_with({kNaN, kNaN});
  EXPECT_EQ(a.flags & protocol::step_flag_absorption, 0u);
  EXPECT_EQ(a.values.u_in, p.values.u_in);
  EXPECT_EQ(a.values.u_out, p.values.u_out);
  const auto status = absorbing.logic.local_control({{"command", "status"}}).reply;
  EXPECT_EQ(status["absorption"]["skipped_non_finite"], 2);
  auto req = absorbing.request({std::numeric_limits<double>::infinity(), 0.0});
  EXPECT_THAT(error_of(feed(absorbing.logic, req), ErrorCode::non_finite),
              HasSubstr("eta_gauge[0] is inf"));
}

TEST(SessionAbsorption, NoCorrectionWhileTheSourceRamps) {
  SessionLogic logic(1, config());
  protocol::Scene s = absorbing_flume();
  nlohmann::json ramped = airy();
  ramped["ramp_periods"] = 0.1;  // ramps over 0.12 s, about 12 steps
  ASSERT_EQ(only_frame(feed(logic, hello(s, ramped))).type, MessageType::welcome);
  int ramping_steps = 0;
  for (std::uint64_t k = 0; k < 20; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    const Reply r = only_frame(feed(logic, protocol::StepRequest{k, t, 0.01, {0.05, 0.05}, {}}));
    const auto reply = protocol::decode_step_reply(r.payload);
    const bool ramping = (reply.flags & protocol::step_flag_ramp) != 0;
    ramping_steps += ramping;
    EXPECT_EQ(ramping, k < 11 || (k == 11 && ramping)) << k;  // the 12th step ends on the ramp's end
    EXPECT_EQ((reply.flags & protocol::step_flag_absorption) != 0, !ramping) << k;
  }
  EXPECT_GE(ramping_steps, 11);
}

TEST(SessionAbsorption, NonBooleanOrMissingGaugesAreRejectedWithTheKey) {
  for (const nlohmann::json& bad : {nlohmann::json::object(), nlohmann::json("yes"), nlohmann::json(1),
                                    nlohmann::json::parse(R"({"gain": "piston"})")}) {
    SessionLogic logic(1, config());
    EXPECT_THAT(error_of(raw_hello(logic, bad), ErrorCode::bad_payload),
                HasSubstr("hello.scene.absorption: expected true or false"))
        << bad.dump();
  }
  for (std::size_t n : {0u, 1u}) {
    SessionLogic logic(1, config());
    protocol::Scene s = absorbing_flume();
    s.gauge_x.resize(n);
    EXPECT_THAT(error_of(feed(logic, hello(s)), ErrorCode::bad_scene),
                HasSubstr("hello.scene.absorption: true (the default) needs the gauges WG_in"));
  }
  SessionLogic logic(1, config());  // without absorption no gauge is needed
  protocol::Scene s = plain_flume();
  s.gauge_x.clear();
  EXPECT_EQ(only_frame(feed(logic, hello(s))).type, MessageType::welcome);
}

TEST(SessionAbsorption, HelloSettingRoundTripsThroughTheCodecAndDefaultsToTrue) {
  EXPECT_TRUE(protocol::decode_hello(protocol::encode(hello(absorbing_flume()))).scene.absorption);
  EXPECT_FALSE(protocol::decode_hello(protocol::encode(hello(plain_flume()))).scene.absorption);
  const protocol::Bytes plain = protocol::encode(hello(flume()));
  nlohmann::json j = nlohmann::json::parse(plain.begin(), plain.end());
  j["scene"].erase("absorption");
  const std::string text = j.dump();
  EXPECT_TRUE(protocol::decode_hello(protocol::Bytes(text.begin(), text.end())).scene.absorption);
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
    Driver plain(plain_flume(), config(&rec), 2);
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
  double gain = 0.0;
  f.openGroup("/session_000001").openAttribute("absorption_gain").read(H5::PredType::NATIVE_DOUBLE, &gain);
  EXPECT_EQ(gain, kC);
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
