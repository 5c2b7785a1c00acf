// A killed broker restarted with --resume takes its sessions up again (PROTOCOL.md §8,
// "Resuming"): the client library reconnects, the broker serves the recorded steps again and the
// run goes on with replies bit-identical to an uninterrupted run's, across a chain of restarts;
// between the records every step is kept exactly once.

#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "client/coupling_client.hpp"
#include "e2e/resume_fixture.hpp"
#include "support/frames.hpp"
#include "support/raw_socket.hpp"

namespace wavebroker::e2e {
namespace {

using ::testing::HasSubstr;

// The gauges the client sends: a wave-like signal, so that absorption and the checks have work.
std::vector<double> gauges_at(int k) { return {0.02 * std::sin(0.05 * k), 0.015 * std::cos(0.045 * k)}; }

struct Served {
  std::vector<protocol::StepReply> replies;
};

void expect_same(const protocol::StepReply& a, const protocol::StepReply& b, int k) {
  EXPECT_EQ(a.flags, b.flags) << "step " << k;
  EXPECT_EQ(a.values.t, b.values.t) << "step " << k;
  EXPECT_EQ(a.values.eta_in, b.values.eta_in) << "step " << k;
  EXPECT_EQ(a.values.u_in, b.values.u_in) << "step " << k;
  EXPECT_EQ(a.values.u_out, b.values.u_out) << "step " << k;
  EXPECT_EQ(a.values.eta_target, b.values.eta_target) << "step " << k;
}

nlohmann::json fnpf() {
  return {{"kind", "fnpf"}, {"length", 12.0}, {"dx", 0.05}, {"levels", 7}, {"dt", 0.012},
          {"generation", {{"x_begin", 0.0}, {"x_end", 2.0}}},
          {"absorption", {{"x_begin", 8.0}, {"x_end", 12.0}}},
          {"target", {{"kind", "stokes5"}, {"H", 0.05}, {"T", 1.2}}}};
}

// Runs `steps` steps; at each step in `kills` the broker is SIGKILLed just after the reply (the
// last few steps possibly not yet in its record) and a new one started with --resume.
std::vector<protocol::StepReply> run(Resume& t, const nlohmann::json& source, int steps,
                                     const std::vector<int>& kills) {
  t.start("r0.h5");
  client::CouplingClient c(t.options(kills.empty() ? 0.0 : 20.0));
  c.connect(testing_support::flume(), source);
  std::vector<protocol::StepReply> out;
  std::size_t next_kill = 0;
  for (int k = 0; k < steps; ++k) {
    // Before the first kill the record is flushed 10 steps ahead of it (those 10 are sent again);
    // the second comes without a pause (all steps since the last flush are sent again).
    if (next_kill == 0 && !kills.empty() && k == kills[0] - 10) std::this_thread::sleep_for(std::chrono::milliseconds(300));
    out.push_back(c.step(gauges_at(k)));
    if (next_kill < kills.size() && k == kills[next_kill]) {
      t.kill_broker();
      const std::string old = "r" + std::to_string(next_kill) + ".h5";
      ++next_kill;
      t.start("r" + std::to_string(next_kill) + ".h5", {"--resume", (t.dir / old).string()});
    }
  }
  EXPECT_EQ(c.resumes(), static_cast<int>(kills.size()));
  c.bye();
  return out;
}

TEST_F(Resume, AKilledBrokerResumedTwiceGivesTheUninterruptedRunsRepliesBitForBit) {
  const nlohmann::json source = {{"kind", "stokes5"}, {"H", 0.1}, {"T", 1.2}, {"ramp_periods", 2}};
  const auto reference = run(*this, source, 400, {});
  kill_broker();
  port = 0;
  const auto resumed = run(*this, source, 400, {150, 290});
  ASSERT_EQ(resumed.size(), reference.size());
  for (int k = 0; k < 400; ++k) expect_same(resumed[k], reference[k], k);
  kill_broker();
  // Every step in exactly one record of the chain, in order.
  std::vector<std::uint64_t> all;
  const char* groups[] = {"session_000001", "session_000002", "session_000003"};
  for (int i = 0; i < 3; ++i) {
    const auto part = recorded("r" + std::to_string(i) + ".h5", groups[i]);
    all.insert(all.end(), part.begin(), part.end());
  }
  ASSERT_EQ(all.size(), 400u);
  for (std::uint64_t k = 0; k < all.size(); ++k) ASSERT_EQ(all[k], k);
}

TEST_F(Resume, AnFnpfModelResumesBitForBitToo) {
  const auto reference = run(*this, fnpf(), 200, {});
  kill_broker();
  port = 0;
  const auto resumed = run(*this, fnpf(), 200, {120});
  for (int k = 0; k < 200; ++k) expect_same(resumed[k], reference[k], k);
}

TEST_F(Resume, ASwapBeforeTheKillIsServedAgain) {
  start("r0.h5");
  client::CouplingClient ref(options(0.0));
  ref.connect(testing_support::flume(), testing_support::airy());
  std::vector<protocol::StepReply> a;
  for (int k = 0; k < 200; ++k) {
    if (k == 50) ref.control({{"command", "swap_source"}, {"source", testing_support::airy(0.05, 2.0)}, {"fade_time", 1.0}});
    a.push_back(ref.step(gauges_at(k)));
  }
  ref.bye();
  kill_broker();
  port = 0;
  start("r0.h5");
  client::CouplingClient c(options(20.0));
  c.connect(testing_support::flume(), testing_support::airy());
  for (int k = 0; k < 200; ++k) {
    if (k == 50) c.control({{"command", "swap_source"}, {"source", testing_support::airy(0.05, 2.0)}, {"fade_time", 1.0}});
    if (k == 80) {  // mid-fade
      kill_broker();
      start("r1.h5", {"--resume", (dir / "r0.h5").string()});
    }
    expect_same(c.step(gauges_at(k)), a[k], k);
  }
  c.bye();
}

TEST_F(Resume, AWrongTokenAnEndedSessionAndAnUnknownOneAreRefused) {
  start("r0.h5");
  client::CouplingClient c(options(20.0));
  const auto w = c.connect(testing_support::flume(), testing_support::airy());
  for (int k = 0; k < 20; ++k) c.step(gauges_at(k));
  client::CouplingClient ended(options(0.0));
  const auto w2 = ended.connect(testing_support::flume(), testing_support::airy());
  ended.bye();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill_broker();
  start("r1.h5", {"--resume", (dir / "r0.h5").string()});
  auto answer = [&](std::uint64_t id, const std::string& token) {
    testing_support::RawSocket s(port);
    protocol::Hello h = testing_support::hello(testing_support::flume(), testing_support::airy());
    h.client_name = "sph_client";
    h.resume = protocol::Resume{id, token, 20};
    s.send(protocol::frame(h));
    auto f = s.receive();
    EXPECT_TRUE(f);
    return f->first.type == protocol::MessageType::error ? protocol::decode_error(f->second) : protocol::ErrorMessage{};
  };
  EXPECT_EQ(answer(w.session_id, "0123").code, protocol::ErrorCode::unauthorized);
  EXPECT_THAT(answer(w2.session_id, w2.resume_token).message, HasSubstr("ended with bye"));
  EXPECT_THAT(answer(77, "x").message, HasSubstr("not one this broker can take up"));
  // The session's own client still takes it up after the wrong tries.
  EXPECT_NO_THROW(c.step(gauges_at(20)));
  EXPECT_EQ(c.resumes(), 1);
}

TEST_F(Resume, TheResumeRecordMayNotBeTheNewRecord) {
  start("r0.h5");
  kill_broker();
  const std::string out = (dir / "out.txt").string();
  EXPECT_NE(run_to_file({WAVEBROKER_EXE, "--port", "0", "--record", (dir / "r0.h5").string(), "--resume",
                         (dir / "r0.h5").string(), "--secret-file", (dir / "s2").string()}, out, true), 0);
  EXPECT_THAT(slurp(out), HasSubstr("give the new record another name"));
}

}  // namespace
}  // namespace wavebroker::e2e
