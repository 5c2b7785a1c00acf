// The C API (client/wavebroker.h) against a broker in this process: a session the same as the C++
// client's, the named gauges in the wire's order, and every failure as a return code and a text,
// with no exception crossing the C boundary.

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "client/coupling_client.hpp"
#include "client/wavebroker.h"
#include "server/embedded_broker.hpp"

namespace wavebroker {
namespace {

using ::testing::HasSubstr;

server::BrokerOptions any_port() {
  server::BrokerOptions o;
  o.port = 0;
  return o;
}

struct FlumeScene {
  std::vector<double> z, gauges{1.0, 2.0};
  wb_scene s;
  FlumeScene() {
    for (int k = 0; k < 20; ++k) z.push_back(-0.4 + (k + 0.5) * 0.02);
    wb_scene_init(&s);
    s.depth = 0.4;
    s.dp = 0.02;
    s.dt_coupling = 0.01;
    s.inlet = {-0.08, z.data(), z.size()};
    s.outlet = {4.08, z.data(), z.size()};
    s.wg_in_x = 0.16;
    s.wg_out_x = 3.84;
    s.gauges_x = gauges.data();
    s.n_gauges = gauges.size();
  }
};

TEST(CApi, SceneDefaultsAreGravityAndAbsorption) {
  wb_scene s;
  wb_scene_init(&s);
  EXPECT_EQ(s.g, 9.81);
  EXPECT_EQ(s.absorption, 1);
  EXPECT_EQ(s.n_gauges, 0u);
  EXPECT_EQ(s.n_two_way, 0u);
  EXPECT_EQ(s.gauges_x, nullptr);
}

// The C API gives the values the C++ client gets for the same scene, step for step, bit for bit.
TEST(CApi, ASessionGivesWhatTheCppClientGets) {
  server::EmbeddedBroker broker(any_port());
  FlumeScene f;
  const char* source = R"({"kind": "airy", "H": 0.1, "T": 1.2})";
  wb_client* c = wb_connect("127.0.0.1", broker.port(), 5.0, "c_api_test", &f.s, source);
  ASSERT_NE(c, nullptr) << wb_last_error();
  EXPECT_GT(wb_session_id(c), 0u);

  client::ClientOptions o;
  o.port = broker.port();
  client::CouplingClient cpp(o);
  protocol::Scene scene;
  scene.depth = 0.4;
  scene.dp = 0.02;
  scene.dt_coupling = 0.01;
  scene.inlet = {-0.08, f.z};
  scene.outlet = {4.08, f.z};
  scene.gauge_x = {0.16, 3.84, 1.0, 2.0};  // WG_in, WG_out, then the others
  cpp.connect(scene, nlohmann::json::parse(source));

  wb_values v;
  ASSERT_EQ(wb_initial(c, &v), 0);
  EXPECT_EQ(v.t, 0.0);
  ASSERT_EQ(v.n_in, f.z.size());
  ASSERT_EQ(v.n_out, f.z.size());
  const std::vector<double> eta_g{0.002, -0.001};
  for (int k = 0; k < 300; ++k) {  // past the ramp (2 periods): the absorption acts
    const double eta_in = 0.003 * std::sin(0.1 * k), eta_out = -0.002;
    ASSERT_EQ(wb_step(c, eta_in, eta_out, eta_g.data(), nullptr, &v), 0) << wb_error(c);
    const auto& r = cpp.step(std::vector<double>{eta_in, eta_out, eta_g[0], eta_g[1]});
    ASSERT_EQ(v.t, r.values.t);
    EXPECT_EQ(v.flags, r.flags);
    EXPECT_EQ(v.eta_in, r.values.eta_in);
    for (std::size_t i = 0; i < v.n_in; ++i) ASSERT_EQ(v.u_in[i], r.values.u_in[i]) << k;
    for (std::size_t i = 0; i < v.n_out; ++i) ASSERT_EQ(v.u_out[i], r.values.u_out[i]) << k;
    EXPECT_EQ(v.eta_target_wg_in, r.values.eta_target[0]);
    EXPECT_EQ(v.eta_target_wg_out, r.values.eta_target[1]);
    EXPECT_EQ(v.eta_target[0], r.values.eta_target[2]);
    EXPECT_EQ(v.eta_target[1], r.values.eta_target[3]);
  }
  EXPECT_NE(v.flags & 4u, 0u);  // absorption corrected the last step
  EXPECT_NEAR(wb_time(c), 3.0, 1e-12);
  // The reconnect window (its use: tests/e2e/test_resume.cpp through the C++ client).
  EXPECT_EQ(wb_set_reconnect(nullptr, 10.0), -1);
  EXPECT_EQ(wb_set_reconnect(c, -1.0), -1);
  EXPECT_THAT(wb_error(c), ::testing::HasSubstr("reconnect_for -1 s"));
  EXPECT_EQ(wb_set_reconnect(c, 1e6), -1);
  EXPECT_EQ(wb_set_reconnect(c, 120.0), 0);
  EXPECT_EQ(wb_bye(c), 0);
  cpp.bye();
}

TEST(CApi, FailuresAreCodesAndTextsNotExceptions) {
  FlumeScene f;
  // No broker: NULL and the reason.
  server::EmbeddedBroker gone(any_port());
  const std::uint16_t port = gone.port();
  gone.stop();
  EXPECT_EQ(wb_connect("127.0.0.1", port, 2.0, "x", &f.s, nullptr), nullptr);
  EXPECT_THAT(wb_last_error(), HasSubstr("cannot connect to the broker"));
  EXPECT_EQ(wb_connect("127.0.0.1", port, 2.0, "x", nullptr, nullptr), nullptr);
  EXPECT_THAT(wb_last_error(), HasSubstr("scene is NULL"));

  server::EmbeddedBroker broker(any_port());
  EXPECT_EQ(wb_connect("127.0.0.1", broker.port(), 2.0, "x", &f.s, "{not json"), nullptr);
  EXPECT_THAT(wb_last_error(), HasSubstr("source_json is not JSON"));
  // A scene the broker refuses: its error code (bad_scene = 12) and message.
  FlumeScene bad;
  bad.s.depth = -1.0;
  EXPECT_EQ(wb_connect("127.0.0.1", broker.port(), 2.0, "x", &bad.s, nullptr), nullptr);
  EXPECT_THAT(wb_last_error(), HasSubstr("bad_scene"));
  // A count without its array, and a timeout that is not a number of seconds, are refused here.
  FlumeScene no_array;
  no_array.s.gauges_x = nullptr;
  EXPECT_EQ(wb_connect("127.0.0.1", broker.port(), 2.0, "x", &no_array.s, nullptr), nullptr);
  EXPECT_THAT(wb_last_error(), HasSubstr("scene.gauges_x is NULL"));
  FlumeScene no_levels;  // (its own object: a FlumeScene's scene points into its vectors)
  no_levels.s.inlet.z = nullptr;
  EXPECT_EQ(wb_connect("127.0.0.1", broker.port(), 2.0, "x", &no_levels.s, nullptr), nullptr);
  EXPECT_THAT(wb_last_error(), HasSubstr("scene.inlet.z is NULL"));
  EXPECT_EQ(wb_connect("127.0.0.1", broker.port(), INFINITY, "x", &f.s, nullptr), nullptr);
  EXPECT_THAT(wb_last_error(), HasSubstr("timeout inf s: expected (0, 86400] s"));

  wb_client* c = wb_connect("127.0.0.1", broker.port(), 2.0, "x", &f.s, nullptr);
  ASSERT_NE(c, nullptr) << wb_last_error();
  wb_values v;
  EXPECT_EQ(wb_step(c, 0.0, 0.0, nullptr, nullptr, &v), -1);  // n_gauges = 2 but no array
  EXPECT_THAT(wb_error(c), HasSubstr("eta_gauges is NULL"));
  EXPECT_EQ(wb_step(c, 0.0, 0.0, f.gauges.data(), nullptr, nullptr), -1);
  EXPECT_THAT(wb_error(c), HasSubstr("out is NULL"));
  const double inf = INFINITY;  // a non-finite reading: the broker's non_finite (11)
  EXPECT_EQ(wb_step(c, inf, 0.0, f.gauges.data(), nullptr, &v), 11);
  EXPECT_THAT(wb_error(c), HasSubstr("non_finite"));
  wb_free(c);
  wb_free(nullptr);
  EXPECT_EQ(wb_bye(nullptr), -1);
  EXPECT_STREQ(wb_error(nullptr), "");
}

}  // namespace
}  // namespace wavebroker
