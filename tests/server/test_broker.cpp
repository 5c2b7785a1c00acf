// Broker and coupling client in one process over loopback: normal sessions, many at once, and
// every transport-level bad input while another session keeps being served.

#include <chrono>
#include <filesystem>
#include <optional>
#include <thread>

#include <H5Cpp.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "client/coupling_client.hpp"
#include "server/embedded_broker.hpp"
#include "support/frames.hpp"
#include "support/raw_socket.hpp"

namespace wavebroker::server {
namespace {

using namespace testing_support;
using client::CouplingClient;
using client::CouplingError;
using protocol::ErrorCode;
using protocol::MessageType;
using ::testing::HasSubstr;

/// Broker options for tests: a port the system picks.
BrokerOptions any_port(BrokerOptions o = {}) {
  o.port = 0;
  return o;
}

client::ClientOptions options_for(std::uint16_t port) {
  client::ClientOptions o;
  o.port = port;
  o.timeout = 5.0;
  return o;
}

// Runs `steps` coupling steps and returns the last inlet elevation.
double run_steps(CouplingClient& c, int steps) {
  std::vector<double> gauges(c.scene().gauge_x.size(), 0.0);
  double eta = 0.0;
  for (int k = 0; k < steps; ++k) eta = c.step(gauges).values.eta_in;
  return eta;
}

/// Expects the broker to answer with one error frame of `code`, then close the connection.
void expect_error_then_close(RawSocket& s, ErrorCode code) {
  auto f = s.receive();
  ASSERT_TRUE(f) << "no error frame before the broker closed";
  ASSERT_EQ(f->first.type, MessageType::error);
  EXPECT_EQ(protocol::decode_error(f->second).code, code);
  EXPECT_TRUE(s.closed_by_peer());
}

TEST(Broker, ServesAFullSession) {
  EmbeddedBroker broker{any_port()};
  CouplingClient c(options_for(broker.port()));
  const auto& w = c.connect(flume(), airy());
  EXPECT_EQ(w.source["kind"], "airy");
  run_steps(c, 200);
  EXPECT_NEAR(c.time(), 2.0, 1e-9);
  const auto status = c.control({{"command", "status"}});
  EXPECT_EQ(status["step"], 200);
  c.bye();
}

TEST(Broker, ServesSixteenConcurrentSessionsEachWithItsOwnState) {
  EmbeddedBroker broker{any_port()};
  std::vector<std::thread> clients;
  std::vector<double> last(16, 0.0);
  std::atomic<int> failures{0};
  for (int i = 0; i < 16; ++i) {
    clients.emplace_back([&, i] {
      try {
        CouplingClient c(options_for(broker.port()));
        c.connect(flume(), airy(0.02 + 0.005 * i, 1.2));  // each session its own wave
        last[i] = run_steps(c, 137);
        c.bye();
      } catch (const std::exception& e) {
        ++failures;
        ADD_FAILURE() << "client " << i << ": " << e.what();
      }
    });
  }
  for (auto& t : clients) t.join();
  EXPECT_EQ(failures, 0);
  for (int i = 1; i < 16; ++i) {
    // eta_in at t = 1.37 s scales with the session's own H (same T, same phase, no ramp)
    EXPECT_NEAR(last[i] / last[0], (0.02 + 0.005 * i) / 0.02, 1e-9) << i;
  }
}

class BrokerBadInput : public ::testing::Test {
 protected:
  EmbeddedBroker broker{any_port()};
  CouplingClient good{options_for(broker.port())};

  void SetUp() override {
    good.connect(flume(), airy());
    run_steps(good, 10);
  }
  void TearDown() override {
    // The good session is unaffected by whatever the bad one did.
    run_steps(good, 10);
    EXPECT_EQ(good.next_step(), 20u);
    good.bye();
  }
  protocol::Bytes hello_frame() { return protocol::frame(hello(plain_flume())); }
};

TEST_F(BrokerBadInput, WrongMagic) {
  RawSocket s(broker.port());
  auto f = hello_frame();
  f[1] = 'X';
  s.send(f);
  expect_error_then_close(s, ErrorCode::bad_magic);
}

TEST_F(BrokerBadInput, UnsupportedVersion) {
  RawSocket s(broker.port());
  auto f = hello_frame();
  f[4] = 9;
  s.send(f);
  expect_error_then_close(s, ErrorCode::unsupported_version);
}

TEST_F(BrokerBadInput, OversizeLength) {
  RawSocket s(broker.port());
  auto f = hello_frame();
  f.resize(protocol::kHeaderSize);
  f[8] = 0; f[9] = 0; f[10] = 0; f[11] = 0x40;  // 1 GiB: refused from the header alone
  s.send(f);
  expect_error_then_close(s, ErrorCode::oversize);
}

TEST_F(BrokerBadInput, UnknownMessageType) {
  RawSocket s(broker.port());
  auto f = hello_frame();
  f[6] = 77;
  s.send(f);
  expect_error_then_close(s, ErrorCode::unknown_type);
}

TEST_F(BrokerBadInput, CorruptPayload) {
  RawSocket s(broker.port());
  auto f = hello_frame();
  f[protocol::kHeaderSize + 3] ^= 0x20;
  s.send(f);
  expect_error_then_close(s, ErrorCode::bad_checksum);
}

TEST_F(BrokerBadInput, MalformedHeaderBytes) {
  RawSocket s(broker.port());
  s.send(protocol::Bytes(16, 0xAB));
  expect_error_then_close(s, ErrorCode::bad_magic);
}

TEST_F(BrokerBadInput, StepBeforeHello) {
  RawSocket s(broker.port());
  s.send(protocol::frame(protocol::StepRequest{0, 0.0, 0.01, {0.0, 0.0}, {}}));
  expect_error_then_close(s, ErrorCode::bad_state);
}

TEST_F(BrokerBadInput, StepsOutOfOrderAndNaN) {
  {
    RawSocket s(broker.port());
    s.send(hello_frame());
    ASSERT_EQ(s.receive()->first.type, MessageType::welcome);
    s.send(protocol::frame(protocol::StepRequest{5, 0.0, 0.01, {0.0, 0.0}, {}}));
    expect_error_then_close(s, ErrorCode::step_out_of_order);
  }
  {
    RawSocket s(broker.port());
    s.send(hello_frame());
    ASSERT_EQ(s.receive()->first.type, MessageType::welcome);
    s.send(protocol::frame(protocol::StepRequest{0, 0.0, 0.01, {0.0, INFINITY}, {}}));
    expect_error_then_close(s, ErrorCode::non_finite);
  }
  {
    RawSocket s(broker.port());
    s.send(hello_frame());
    ASSERT_EQ(s.receive()->first.type, MessageType::welcome);
    s.send(protocol::frame(protocol::StepRequest{0, 0.0, 0.01, {0.0}, {}}));  // 1 of 2 gauges
    expect_error_then_close(s, ErrorCode::wrong_length);
  }
}

TEST_F(BrokerBadInput, TruncatedFrameThenDisconnect) {
  RawSocket s(broker.port());
  s.send(hello_frame());
  ASSERT_EQ(s.receive()->first.type, MessageType::welcome);
  auto step = protocol::frame(protocol::StepRequest{0, 0.0, 0.01, {0.0, 0.0}, {}});
  step.resize(step.size() / 2);  // disconnect mid-step
  s.send(step);
  s.close();
  for (int i = 0; i < 100 && broker.live_sessions() > 1; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(broker.live_sessions(), 1u);  // only the good session is left
}

TEST_F(BrokerBadInput, HalfClosedMidHeaderGetsTruncated) {
  RawSocket s(broker.port());
  auto f = hello_frame();
  f.resize(10);  // 10 of the 16 header bytes
  s.send(f);
  s.shutdown_write();
  auto e = s.receive();
  ASSERT_TRUE(e) << "no error frame";
  ASSERT_EQ(e->first.type, MessageType::error);
  const auto err = protocol::decode_error(e->second);
  EXPECT_EQ(err.code, ErrorCode::truncated);
  EXPECT_THAT(err.message, HasSubstr("frame header: the stream ended after 10 of 16 bytes"));
  EXPECT_TRUE(s.closed_by_peer());
}

TEST_F(BrokerBadInput, HalfClosedMidPayloadGetsTruncated) {
  RawSocket s(broker.port());
  s.send(hello_frame());
  ASSERT_EQ(s.receive()->first.type, MessageType::welcome);
  auto step = protocol::frame(protocol::StepRequest{0, 0.0, 0.01, {0.0, 0.0}, {}});
  step.resize(16 + 20);  // the header and 20 of the 48 payload bytes
  s.send(step);
  s.shutdown_write();
  auto e = s.receive();
  ASSERT_TRUE(e) << "no error frame";
  const auto err = protocol::decode_error(e->second);
  EXPECT_EQ(err.code, ErrorCode::truncated);
  EXPECT_THAT(err.message, HasSubstr("step_request: the stream ended after 20 of the 48 payload bytes"));
  EXPECT_TRUE(s.closed_by_peer());
}

TEST_F(BrokerBadInput, StreamEndingBetweenFramesIsNotTruncated) {
  RawSocket s(broker.port());
  s.send(hello_frame());
  ASSERT_EQ(s.receive()->first.type, MessageType::welcome);
  s.shutdown_write();
  EXPECT_FALSE(s.receive());  // the broker closes without an error frame
}

TEST(BrokerTimeouts, HelloDeadlineCountsFromConnectingWhateverElseArrives) {
  BrokerOptions o;
  o.limits.hello_timeout = 0.6;
  o.control_secret = "s3cret";
  EmbeddedBroker broker(any_port(o));
  RawSocket s(broker.port());
  const auto connected = std::chrono::steady_clock::now();
  // A status every 0.1 s, each answered, never a hello: the connection still ends at 0.6 s.
  std::optional<protocol::ErrorMessage> error;
  while (!error && std::chrono::steady_clock::now() - connected < std::chrono::seconds(10)) {
    s.send(protocol::frame(protocol::Control{{{"command", "status"}, {"auth", "s3cret"}}}));
    auto f = s.receive();
    ASSERT_TRUE(f) << "closed without an error frame";
    if (f->first.type == MessageType::error) error = protocol::decode_error(f->second);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - connected).count();
  ASSERT_TRUE(error) << "still open after " << elapsed << " s";
  EXPECT_EQ(error->code, ErrorCode::timeout);
  EXPECT_THAT(error->message, HasSubstr("no hello within 0.6 s of connecting"));
  EXPECT_GE(elapsed, 0.6);
  EXPECT_LT(elapsed, 5.0);  // before the fix, each status restarted the deadline: never
}

TEST(BrokerTimeouts, SilentClientsAreClosedWithATimeoutError) {
  BrokerOptions o;
  o.limits.hello_timeout = 0.2;
  o.limits.idle_timeout = 0.3;
  EmbeddedBroker broker(any_port(o));
  {
    RawSocket s(broker.port());  // never says hello
    expect_error_then_close(s, ErrorCode::timeout);
  }
  {
    RawSocket s(broker.port());
    s.send(protocol::frame(hello()));
    ASSERT_EQ(s.receive()->first.type, MessageType::welcome);
    // ... then goes silent mid-run
    expect_error_then_close(s, ErrorCode::timeout);
  }
}

TEST(BrokerClient, ErrorFramesBecomeCouplingErrorsWithTheirCode) {
  EmbeddedBroker broker{any_port()};
  CouplingClient c(options_for(broker.port()));
  protocol::Scene bad = plain_flume();
  bad.gauge_x = {};
  c.connect(bad, airy());
  try {
    std::vector<double> wrong = {0.0, 0.0};  // two values, the hello declared none
    c.step(wrong);
    FAIL() << "no error";
  } catch (const CouplingError& e) {
    ASSERT_TRUE(e.code());
    EXPECT_EQ(*e.code(), ErrorCode::wrong_length);
    EXPECT_THAT(e.what(), HasSubstr("wrong_length"));
  }
}

TEST(BrokerClient, ConnectionRefusedIsAClearError) {
  std::uint16_t port;
  {
    EmbeddedBroker broker{any_port()};
    port = broker.port();
  }  // broker gone: nobody listens there now
  CouplingClient c(options_for(port));
  try {
    c.connect(flume());
    FAIL() << "connected to nothing";
  } catch (const CouplingError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is wavebroker running?"));
  }
}

TEST(BrokerShutdown, SessionsGetByeAndTheRecordKeepsEveryStep) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("wb_broker_" + std::to_string(::getpid()) + ".h5")).string();
  BrokerOptions o;
  o.record_path = path;
  auto broker = std::make_unique<EmbeddedBroker>(any_port(o));
  CouplingClient c(options_for(broker->port()));
  c.connect(flume(), airy());
  run_steps(c, 123);
  broker->stop();  // as SIGTERM: bye to the session, record flushed and closed
  std::vector<double> g(2, 0.0);
  try {
    c.step(g);
    FAIL() << "broker still answering";
  } catch (const CouplingError& e) {
    EXPECT_THAT(e.what(), HasSubstr("shutdown"));
  }
  broker.reset();
  H5::H5File f(path, H5F_ACC_RDONLY);
  EXPECT_EQ(f.openDataSet("/session_000001/step").getSpace().getSimpleExtentNpoints(), 123);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace wavebroker::server

namespace wavebroker::server {
namespace {

using namespace testing_support;

TEST(BrokerRecord, BadSessionsLoseNoRecordOfTheirOwnOrOthers) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("wb_record_" + std::to_string(::getpid()) + ".h5")).string();
  BrokerOptions o;
  o.port = 0;
  o.record_path = path;
  auto broker = std::make_unique<EmbeddedBroker>(o);
  client::ClientOptions co;
  co.port = broker->port();
  client::CouplingClient good(co);
  good.connect(plain_flume(), airy());
  std::vector<double> g(2, 0.0);
  for (int k = 0; k < 50; ++k) good.step(g);
  {
    client::CouplingClient bad(co);
    bad.connect(plain_flume(), airy());
    for (int k = 0; k < 10; ++k) bad.step(g);
    std::vector<double> inf = {0.0, INFINITY};  // non_finite: no reading is infinite
    EXPECT_THROW(bad.step(inf), client::CouplingError);
  }
  for (int k = 0; k < 50; ++k) good.step(g);
  good.bye();
  broker.reset();
  H5::H5File f(path, H5F_ACC_RDONLY);
  EXPECT_EQ(f.openDataSet("/session_000001/step").getSpace().getSimpleExtentNpoints(), 100);
  EXPECT_EQ(f.openDataSet("/session_000002/step").getSpace().getSimpleExtentNpoints(), 10);
  H5::DataSet events = f.openDataSet("/session_000002/events");
  const auto n = events.getSpace().getSimpleExtentNpoints();
  std::vector<char*> text(static_cast<std::size_t>(n));
  H5::StrType str(H5::PredType::C_S1, H5T_VARIABLE);
  events.read(text.data(), str);
  bool saw_error = false;
  for (char* line : text) saw_error |= std::string(line).find("non_finite") != std::string::npos;
  EXPECT_TRUE(saw_error);
  H5Dvlen_reclaim(str.getId(), events.getSpace().getId(), H5P_DEFAULT, text.data());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace wavebroker::server

namespace wavebroker::server {
namespace {

using namespace testing_support;

TEST(BrokerLimits, ConnectionsBeyondMaxSessionsGetBusyAndLaterOnesAreServed) {
  BrokerOptions o;
  o.port = 0;
  o.max_sessions = 2;
  EmbeddedBroker broker(o);
  client::ClientOptions co;
  co.port = broker.port();
  auto a = std::make_unique<client::CouplingClient>(co);
  client::CouplingClient b(co);
  a->connect(flume(), airy());
  b.connect(flume(), airy());
  {
    RawSocket third(broker.port());
    third.send(protocol::frame(hello()));
    auto f = third.receive();
    ASSERT_TRUE(f);
    ASSERT_EQ(f->first.type, protocol::MessageType::error);
    EXPECT_EQ(protocol::decode_error(f->second).code, protocol::ErrorCode::busy);
  }
  a->bye();
  a.reset();
  for (int i = 0; i < 100 && broker.live_sessions() > 1; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  client::CouplingClient c(co);
  EXPECT_NO_THROW(c.connect(flume(), airy()));
  std::vector<double> g(2, 0.0);
  EXPECT_NO_THROW(c.step(g));
}

TEST(BrokerFlow, PipelinedRequestsAreAllAnsweredInOrder) {
  // A client may send ahead; the broker reads on only as its replies are written (back-pressure)
  // and still answers every request, in order.
  BrokerOptions o;
  o.port = 0;
  EmbeddedBroker broker(o);
  RawSocket s(broker.port());
  protocol::Bytes burst = protocol::frame(hello());
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const auto f = protocol::frame(protocol::StepRequest{static_cast<std::uint64_t>(k), 0.01 * k, 0.01, {0.0, 0.0}, {}});
    burst.insert(burst.end(), f.begin(), f.end());
  }
  s.send(burst);
  ASSERT_EQ(s.receive()->first.type, protocol::MessageType::welcome);
  for (int k = 0; k < n; ++k) {
    auto f = s.receive();
    ASSERT_TRUE(f) << "reply " << k << " missing";
    ASSERT_EQ(f->first.type, protocol::MessageType::step_reply) << k;
    EXPECT_EQ(protocol::decode_step_reply(f->second).step, static_cast<std::uint64_t>(k));
  }
}

}  // namespace
}  // namespace wavebroker::server

namespace wavebroker::server {
namespace {

using namespace testing_support;

nlohmann::json control_over(RawSocket& s, const nlohmann::json& body) {
  s.send(protocol::frame(protocol::Control{body}));
  auto f = s.receive();
  EXPECT_TRUE(f);
  EXPECT_EQ(f->first.type, protocol::MessageType::control_reply);
  return protocol::decode_control_reply(f->second).body;
}

TEST(BrokerControl, AControlConnectionListsSessionsAndSwapsAnothersSource) {
  BrokerOptions o;
  o.port = 0;
  o.control_secret = "s3cret";
  EmbeddedBroker broker(o);
  client::ClientOptions co;
  co.port = broker.port();
  client::CouplingClient run(co);
  run.connect(flume(), airy(0.1, 1.2));
  std::vector<double> g(2, 0.0);
  for (int k = 0; k < 20; ++k) run.step(g);

  RawSocket ctl(broker.port());  // no hello: a control-only connection (wavebroker ctl)
  const auto status = control_over(ctl, {{"command", "status"}, {"auth", "s3cret"}});
  ASSERT_EQ(status["ok"], true);
  ASSERT_TRUE(status["sessions"].is_array());  // one type per field: the list, and the count
  ASSERT_EQ(status["sessions"].size(), 2u);    // the session and this control connection
  EXPECT_EQ(status["open_sessions"], 2);
  EXPECT_EQ(status["sessions"][0]["session_id"], 1);
  EXPECT_EQ(status["sessions"][0]["step"], 20);
  EXPECT_EQ(status["sessions"][1]["ready"], false);
  // A status for the running session, asked from here, has the count and no list.
  const auto one = control_over(ctl, {{"command", "status"}, {"session", 1}, {"auth", "s3cret"}});
  EXPECT_EQ(one["open_sessions"], 2);
  EXPECT_FALSE(one.contains("sessions"));

  const auto swap = control_over(ctl, {{"command", "swap_source"}, {"session", 1}, {"auth", "s3cret"},
                                       {"source", airy(0.05, 2.0)}, {"fade_time", 0.5}});
  ASSERT_EQ(swap["ok"], true) << swap.dump();
  EXPECT_NEAR(swap["t_from"].get<double>(), 0.2, 1e-9);
  EXPECT_TRUE(run.step(g).flags & protocol::step_flag_crossfade);
  const auto missing = control_over(ctl, {{"command", "status"}, {"session", 99}, {"auth", "s3cret"}});
  EXPECT_EQ(missing["ok"], false);
  for (int k = 0; k < 60; ++k) run.step(g);
  EXPECT_FALSE(run.step(g).flags & protocol::step_flag_crossfade);
  EXPECT_EQ(run.control({{"command", "status"}})["source"]["T"], 2.0);
  run.bye();
}

}  // namespace
}  // namespace wavebroker::server
