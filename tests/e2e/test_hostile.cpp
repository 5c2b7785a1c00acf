// The hostile table (PROTOCOL.md §10): each case is what an attacker on the same machine tries
// against a real wavebroker process, while a well-behaved session steps beside it. Each test
// asserts the broker's answer and that the good session kept stepping, unharmed.

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "client/coupling_client.hpp"
#include "e2e/two_processes.hpp"
#include "support/frames.hpp"
#include "support/raw_socket.hpp"

namespace wavebroker::e2e {
namespace {

using protocol::ErrorCode;
using protocol::MessageType;
using testing_support::RawSocket;
using ::testing::HasSubstr;
using ::testing::Not;
using Clock = std::chrono::steady_clock;

/// A session that steps all the time on its own thread; it notes its slowest reply.
class GoodSession {
 public:
  explicit GoodSession(std::uint16_t port) : thread_([this, port] { run(port); }) {
    for (int i = 0; i < 500 && steps_ < 10 && !failed(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ~GoodSession() {
    stop_ = true;
    thread_.join();
  }
  std::uint64_t steps() const { return steps_; }
  std::uint32_t last_flags() const { return flags_; }
  bool failed() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return !error_.empty();
  }
  /// The slowest reply since the last call [s].
  double take_worst() {
    const std::lock_guard<std::mutex> lock(mutex_);
    const double w = worst_;
    worst_ = 0.0;
    return w;
  }
  /// It is still served: 20 more steps come within 5 s, and it saw no error.
  void expect_unharmed() {
    const std::uint64_t from = steps_;
    for (int i = 0; i < 500 && steps_ < from + 20 && !failed(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_EQ(error_, "") << "the good session failed";
    EXPECT_GE(steps_.load(), from + 20) << "the good session stopped stepping";
  }

 private:
  void run(std::uint16_t port) {
    try {
      client::ClientOptions o;
      o.port = port;
      o.timeout = 20.0;
      client::CouplingClient c(o);
      c.connect(testing_support::flume(), testing_support::airy());
      std::vector<double> gauges(2, 0.0);
      while (!stop_) {
        const auto t0 = Clock::now();
        flags_ = c.step(gauges).flags;
        const double took = std::chrono::duration<double>(Clock::now() - t0).count();
        {
          const std::lock_guard<std::mutex> lock(mutex_);
          worst_ = std::max(worst_, took);
        }
        ++steps_;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      c.bye();
    } catch (const std::exception& e) {
      const std::lock_guard<std::mutex> lock(mutex_);
      error_ = e.what();
    }
  }

  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> steps_{0};
  std::atomic<std::uint32_t> flags_{0};
  mutable std::mutex mutex_;
  std::string error_;
  double worst_ = 0.0;
  std::thread thread_;
};

nlohmann::json fnpf_spec() {
  return {{"kind", "fnpf"}, {"length", 20.0}, {"dx", 0.05}, {"levels", 9}, {"order", 6}, {"dt", 0.012},
          {"generation", {{"x_begin", 0.0}, {"x_end", 4.0}}},
          {"absorption", {{"x_begin", 14.0}, {"x_end", 20.0}}},
          {"ramp", 2.4},
          {"target", {{"kind", "stokes5"}, {"H", 0.1}, {"T", 1.2}}}};
}

nlohmann::json replay_spec(const std::string& file) {
  return {{"kind", "replay"}, {"file", file}, {"time_column", "t"}, {"column", "eta"}, {"x_gauge", 0.0}};
}

class Hostile : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("wb_hostile_" + std::to_string(::getpid()) + "_" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::path data = dir / "data", out = dir / "out", secret_file = dir / "control.secret";
  fs::path log = dir / "broker.log", record = dir / "record.h5";
  pid_t broker = -1;
  std::uint16_t port = 0;

  void SetUp() override {
    fs::create_directories(data);
    fs::create_directories(out);
    std::ofstream(data / "wave.csv") << wave_csv();
  }
  void TearDown() override {
    if (broker > 0) {
      kill(broker, SIGKILL);
      wait_exit(broker);
    }
    fs::remove_all(dir);
  }
  static std::string wave_csv() {
    std::string s = "t,eta\n";
    for (int i = 0; i <= 400; ++i) {
      const double t = 0.05 * i;
      s += std::to_string(t) + "," + std::to_string(0.02 * std::sin(2 * M_PI * t / 1.2)) + "\n";
    }
    return s;
  }
  /// The broker as an operator on a shared machine starts it; `extra` adds or overrides flags.
  void start(std::vector<std::string> extra = {}, bool with_dirs = true) {
    std::vector<std::string> args = {WAVEBROKER_EXE, "--port", "0", "--port-file", (dir / "port").string(),
                                     "--record", record.string(), "--secret-file", secret_file.string(),
                                     "--hello-timeout", "2", "--max-pending", "8", "--max-control", "4",
                                     "--max-sessions", "6", "--max-catch-up", "120"};
    if (with_dirs) {
      for (const std::string& a : {std::string("--data-dir"), data.string(), std::string("--output-dir"), out.string()}) {
        args.push_back(a);
      }
    }
    args.insert(args.end(), extra.begin(), extra.end());
    broker = spawn_to_file(args, log.string(), true);
    for (int i = 0; i < 500 && !fs::exists(dir / "port"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::ifstream in(dir / "port");
    ASSERT_TRUE(in >> port) << "broker did not start: " << slurp(log.string());
  }
  std::string secret() {
    std::ifstream in(secret_file);
    std::string s;
    in >> s;
    return s;
  }
  bool broker_alive() { return ::kill(broker, 0) == 0 && waitpid(broker, nullptr, WNOHANG) == 0; }
  client::ClientOptions client_options(double timeout = 20.0) {
    client::ClientOptions o;
    o.port = port;
    o.timeout = timeout;
    return o;
  }
  /// The one error frame a hello with `source` gets, the connection then closed.
  protocol::ErrorMessage hello_error(const nlohmann::json& source, const protocol::Scene& scene = testing_support::flume()) {
    RawSocket s(port, 30.0);
    s.send(protocol::frame(testing_support::hello(scene, source)));
    return error_then_close(s);
  }
  protocol::ErrorMessage error_then_close(RawSocket& s) {
    auto f = s.receive();
    if (!f || f->first.type != MessageType::error) {
      ADD_FAILURE() << "expected an error frame, got " << (f ? protocol::message_name(f->first.type) : "nothing");
      return {};
    }
    EXPECT_TRUE(s.closed_by_peer());
    return protocol::decode_error(f->second);
  }
  nlohmann::json control(RawSocket& s, const nlohmann::json& body) {
    s.send(protocol::frame(protocol::Control{body}));
    auto f = s.receive();
    if (!f || f->first.type != MessageType::control_reply) {
      ADD_FAILURE() << "no control_reply";
      return {};
    }
    return protocol::decode_control_reply(f->second).body;
  }
};

// ---- Paths belong to the operator ------------------------------------------------------------

TEST_F(Hostile, ReplayOfAnAbsolutePathIsRefusedWithoutReadingIt) {
  start();
  GoodSession good(port);
  const auto e = hello_error(replay_spec("/etc/passwd"));
  EXPECT_EQ(e.code, ErrorCode::bad_source);
  EXPECT_THAT(e.message, HasSubstr("is absolute"));
  EXPECT_THAT(e.message, Not(HasSubstr("root:")));
  good.expect_unharmed();
}

TEST_F(Hostile, ReplayOfADotDotPathIsRefused) {
  start();
  GoodSession good(port);
  std::ofstream(dir / "outside.csv") << wave_csv();
  const auto e = hello_error(replay_spec("../outside.csv"));
  EXPECT_EQ(e.code, ErrorCode::bad_source);
  EXPECT_THAT(e.message, HasSubstr("\"..\""));
  good.expect_unharmed();
}

TEST_F(Hostile, ReplayThroughALinkOutOfTheDataDirIsRefused) {
  start();
  GoodSession good(port);
  std::ofstream(dir / "outside.csv") << wave_csv();
  fs::create_symlink(dir / "outside.csv", data / "link.csv");
  fs::create_directory_symlink("/etc", data / "etc");
  for (const char* name : {"link.csv", "etc/passwd"}) {
    const auto e = hello_error(replay_spec(name));
    EXPECT_EQ(e.code, ErrorCode::bad_source) << name;
    EXPECT_THAT(e.message, HasSubstr("leads out of the directory")) << name;
    EXPECT_THAT(e.message, Not(HasSubstr("root:"))) << name;
  }
  good.expect_unharmed();
}

TEST_F(Hostile, ReplayOfAFifoNeitherBlocksNorIsRead) {
  start();
  GoodSession good(port);
  ASSERT_EQ(::mkfifo((data / "pipe.csv").c_str(), 0644), 0);
  const auto t0 = Clock::now();
  const auto e = hello_error(replay_spec("pipe.csv"));
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 2.0);
  EXPECT_EQ(e.code, ErrorCode::bad_source);
  EXPECT_THAT(e.message, HasSubstr("not a regular file"));
  good.expect_unharmed();
}

TEST_F(Hostile, AFileOutsideTheDataDirCannotBeToldFromAMissingOne) {
  start();
  GoodSession good(port);
  std::ofstream(dir / "outside.csv") << wave_csv();
  fs::create_symlink(dir / "outside.csv", data / "to_existing.csv");
  fs::create_symlink(dir / "missing.csv", data / "to_missing.csv");
  auto answer = [&](const std::string& name, const std::string& as) {
    std::string m = hello_error(replay_spec(name)).message;
    for (auto at = m.find(name); at != std::string::npos; at = m.find(name)) m.replace(at, name.size(), as);
    return m;
  };
  EXPECT_EQ(answer("../outside.csv", "NAME"), answer("../missing.csv", "NAME"));
  EXPECT_EQ(answer((dir / "outside.csv").string(), "NAME"), answer((dir / "missing.csv").string(), "NAME"));
  EXPECT_EQ(answer("to_existing.csv", "NAME"), answer("to_missing.csv", "NAME"));
  EXPECT_THAT(answer("no_such_file.csv", "NAME"), HasSubstr("cannot be read beneath the broker's --data-dir: no such file"));
  good.expect_unharmed();
}

TEST_F(Hostile, ReplayWithoutADataDirIsRefusedSayingHowToAllowIt) {
  start({}, false);
  GoodSession good(port);
  const auto e = hello_error(replay_spec("wave.csv"));
  EXPECT_EQ(e.code, ErrorCode::bad_source);
  EXPECT_THAT(e.message, HasSubstr("--data-dir DIR"));
  good.expect_unharmed();
}

TEST_F(Hostile, AnErrorNeverQuotesTheFilesContents) {
  start();
  GoodSession good(port);
  std::ofstream(data / "shadowlike.csv") << "root:*:20228:0:99999:7:::\n1 2\n3 4\n5 6\n7 8\n";
  const auto e = hello_error(replay_spec("shadowlike.csv"));
  EXPECT_EQ(e.code, ErrorCode::bad_source);
  EXPECT_THAT(e.message, Not(HasSubstr("root")));
  EXPECT_THAT(e.message, Not(HasSubstr("20228")));
  good.expect_unharmed();
}

TEST_F(Hostile, AReplayBeneathTheDataDirIsServed) {
  start();
  GoodSession good(port);
  client::CouplingClient c(client_options());
  const auto& w = c.connect(testing_support::flume(), replay_spec("wave.csv"));
  EXPECT_EQ(w.source["kind"], "replay");
  std::vector<double> g(2, 0.0);
  EXPECT_NO_THROW(c.step(g));
  c.bye();
  good.expect_unharmed();
}

TEST_F(Hostile, AnExistingFileIsNeverReplacedByARecord) {
  start();
  GoodSession good(port);
  std::ofstream(out / "precious.h5") << "keep me";
  nlohmann::json spec = fnpf_spec();
  spec["record"] = {{"file", "precious.h5"}};
  const auto e = hello_error(spec);
  EXPECT_EQ(e.code, ErrorCode::bad_source);
  EXPECT_THAT(e.message, HasSubstr("exists already"));
  EXPECT_EQ(slurp((out / "precious.h5").string()), "keep me");
  good.expect_unharmed();
}

TEST_F(Hostile, ARecordIsNotWrittenThroughALinkOrToAnAbsolutePath) {
  start();
  GoodSession good(port);
  std::ofstream(dir / "victim.txt") << "keep me";
  fs::create_symlink(dir / "victim.txt", out / "link.h5");
  for (const std::string& name : std::vector<std::string>{"link.h5", (dir / "victim.txt").string(), "../victim.txt"}) {
    nlohmann::json spec = fnpf_spec();
    spec["record"] = {{"file", name}};
    const auto e = hello_error(spec);
    EXPECT_EQ(e.code, ErrorCode::bad_source) << name;
  }
  EXPECT_EQ(slurp((dir / "victim.txt").string()), "keep me");
  good.expect_unharmed();
}

TEST_F(Hostile, ARecordWithoutAnOutputDirIsRefused) {
  start({}, false);
  nlohmann::json spec = fnpf_spec();
  spec["record"] = {{"file", "x.h5"}};
  const auto e = hello_error(spec);
  EXPECT_EQ(e.code, ErrorCode::bad_source);
  EXPECT_THAT(e.message, HasSubstr("--output-dir DIR"));
}

TEST_F(Hostile, ASwapCannotReplaceAFileEither) {
  start();
  GoodSession good(port);
  std::ofstream(out / "precious.h5") << "keep me";
  client::CouplingClient c(client_options());
  c.connect(testing_support::flume(), testing_support::airy());
  nlohmann::json spec = fnpf_spec();
  spec["record"] = {{"file", "precious.h5"}};
  const auto reply = c.control({{"command", "swap_source"}, {"source", spec}});
  EXPECT_EQ(reply["ok"], false);
  EXPECT_THAT(reply["error"].get<std::string>(), HasSubstr("exists already"));
  EXPECT_EQ(slurp((out / "precious.h5").string()), "keep me");
  c.bye();
  good.expect_unharmed();
}

TEST_F(Hostile, ARecordBeneathTheOutputDirIsWritten) {
  start();
  nlohmann::json spec = fnpf_spec();
  spec["record"] = {{"file", "fnpf_eta.h5"}};
  client::CouplingClient c(client_options());
  c.connect(testing_support::flume(), spec);
  std::vector<double> g(2, 0.0);
  for (int k = 0; k < 5; ++k) c.step(g);
  c.bye();
  EXPECT_TRUE(fs::is_regular_file(out / "fnpf_eta.h5"));
}

// ---- No session stalls another ---------------------------------------------------------------

TEST_F(Hostile, AModelsLongCatchUpDoesNotStallOtherSessions) {
  start();
  GoodSession good(port);
  good.take_worst();
  nlohmann::json spec = fnpf_spec();
  protocol::Scene late = testing_support::flume();
  late.t_start = 15.0;  // 1250 model steps before the welcome: seconds of work
  const auto t0 = Clock::now();
  client::CouplingClient c(client_options(60.0));
  c.connect(late, spec);
  const double catch_up = std::chrono::duration<double>(Clock::now() - t0).count();
  const double worst = good.take_worst();
  std::cout << "catch-up took " << catch_up << " s; the good session's slowest reply meanwhile " << worst << " s\n";
  EXPECT_LT(worst, std::max(0.5, catch_up / 4.0)) << "a step waited for the other session's catch-up";
  c.bye();
  good.expect_unharmed();
}

TEST_F(Hostile, ASwapsCatchUpDoesNotStallOtherSessions) {
  start();
  GoodSession good(port);
  client::CouplingClient c(client_options(60.0));
  protocol::Scene late = testing_support::flume();
  late.t_start = 15.0;
  c.connect(late, testing_support::airy());
  good.take_worst();
  const auto reply = c.control({{"command", "swap_source"}, {"source", fnpf_spec()}});
  EXPECT_EQ(reply["ok"], true) << reply.dump();
  EXPECT_LT(good.take_worst(), 0.5);
  c.bye();
  good.expect_unharmed();
}

TEST_F(Hostile, AShutdownWhileASourceIsBuiltEndsCleanlyAndKeepsTheRecord) {
  start();
  client::CouplingClient c(client_options(60.0));
  protocol::Scene late = testing_support::flume();
  late.t_start = 15.0;
  c.connect(late, testing_support::airy());
  std::vector<double> g(2, 0.0);
  for (int k = 0; k < 10; ++k) c.step(g);
  std::thread swap([&] {
    try {
      c.control({{"command", "swap_source"}, {"source", fnpf_spec()}});  // seconds of catch-up
    } catch (const client::CouplingError&) {
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  RawSocket s(port);
  EXPECT_EQ(control(s, {{"command", "shutdown"}, {"auth", secret()}})["ok"], true);
  EXPECT_EQ(wait_exit(broker), 0) << slurp(log.string());
  broker = -1;
  swap.join();
  H5::H5File f(record.string(), H5F_ACC_RDONLY);
  EXPECT_EQ(f.openDataSet("session_000001/step").getSpace().getSimpleExtentNpoints(), 10);
}

TEST_F(Hostile, AModelTooLargeForTheBrokerIsRefused) {
  start({"--max-model-nodes", "5000"});
  GoodSession good(port);
  nlohmann::json spec = fnpf_spec();  // 401 x 9 = 3609 nodes: served
  client::CouplingClient c(client_options());
  EXPECT_NO_THROW(c.connect(testing_support::flume(), spec));
  c.bye();
  spec["levels"] = 20;  // 8020 nodes: each step would hold every session longer than allowed
  const auto e = hello_error(spec);
  EXPECT_EQ(e.code, ErrorCode::bad_source);
  EXPECT_THAT(e.message, HasSubstr("--max-model-nodes"));
  good.expect_unharmed();
}

TEST_F(Hostile, TheLargestModelAllowedDelaysOthersByOneOfItsStepsAtMost) {
  start();  // --max-model-nodes 50000 by default
  GoodSession good(port);
  nlohmann::json spec = fnpf_spec();
  spec.erase("dx");
  spec["nx"] = 5555;  // x 9 levels = 49995 nodes
  spec["length"] = 277.7;
  spec["absorption"] = {{"x_begin", 270.0}, {"x_end", 277.7}};
  client::CouplingClient c(client_options(120.0));
  c.connect(testing_support::flume(), spec);
  std::vector<double> g(2, 0.0);
  good.take_worst();
  const auto t0 = Clock::now();
  for (int k = 0; k < 20; ++k) c.step(g);
  const double per_step = std::chrono::duration<double>(Clock::now() - t0).count() / 20.0;
  const double worst = good.take_worst();
  std::cout << "a 49995-node FNPF session steps in " << per_step * 1e3 << " ms; the good session's "
            << "slowest reply meanwhile " << worst * 1e3 << " ms\n";
  EXPECT_LT(worst, 2.0 * per_step + 0.05);  // it waits for at most one of those steps
  c.bye();
  good.expect_unharmed();
}

TEST_F(Hostile, ACatchUpBeyondTheOperatorsLimitIsRefused) {
  start();
  nlohmann::json spec = fnpf_spec();
  spec["max_catch_up"] = 1e6;
  auto e = hello_error(spec);
  EXPECT_EQ(e.code, ErrorCode::bad_source);
  EXPECT_THAT(e.message, HasSubstr("--max-catch-up"));
  protocol::Scene late = testing_support::flume();
  late.t_start = 1000.0;  // past the operator's 120 s
  e = hello_error(fnpf_spec(), late);
  EXPECT_EQ(e.code, ErrorCode::bad_source);
  EXPECT_THAT(e.message, HasSubstr("max_catch_up"));
}

// ---- Control is authenticated ----------------------------------------------------------------

TEST_F(Hostile, NobodyListsTheSessionsWithoutTheSecret) {
  start();
  GoodSession good(port);
  RawSocket s(port);
  s.send(protocol::frame(protocol::Control{{{"command", "status"}}}));
  const auto e = error_then_close(s);
  EXPECT_EQ(e.code, ErrorCode::unauthorized);
  good.expect_unharmed();
}

TEST_F(Hostile, NobodyShutsTheBrokerDownWithoutTheSecret) {
  start();
  GoodSession good(port);
  for (const nlohmann::json& body : {nlohmann::json{{"command", "shutdown"}},
                                     nlohmann::json{{"command", "shutdown"}, {"auth", "guess"}}}) {
    RawSocket s(port);
    s.send(protocol::frame(protocol::Control{body}));
    EXPECT_EQ(error_then_close(s).code, ErrorCode::unauthorized);
  }
  // Not even a session over its own connection.
  client::CouplingClient c(client_options());
  c.connect(testing_support::flume(), testing_support::airy());
  EXPECT_THROW(c.control({{"command", "shutdown"}}), client::CouplingError);
  EXPECT_TRUE(broker_alive());
  good.expect_unharmed();
}

TEST_F(Hostile, NobodySwapsAnotherSessionsSourceWithoutTheSecret) {
  start();
  GoodSession good(port);
  RawSocket s(port);
  s.send(protocol::frame(protocol::Control{{{"command", "swap_source"}, {"session", 1},
                                            {"source", testing_support::airy(0.05, 2.0)}}}));
  EXPECT_EQ(error_then_close(s).code, ErrorCode::unauthorized);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(good.last_flags() & protocol::step_flag_crossfade, 0u);
  good.expect_unharmed();
}

TEST_F(Hostile, AnotherSessionsStatusNeedsTheSecretEvenFromASession) {
  start();
  GoodSession good(port);
  client::CouplingClient c(client_options());
  c.connect(testing_support::flume(), testing_support::airy());
  EXPECT_THROW(c.control({{"command", "status"}, {"session", 1}}), client::CouplingError);
  good.expect_unharmed();
}

TEST_F(Hostile, WithTheSecretTheOperatorListsSwapsAndShutsDown) {
  start();
  GoodSession good(port);
  struct stat st {};
  ASSERT_EQ(::stat(secret_file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);  // readable by its owner only
  EXPECT_EQ(secret().size(), 64u);
  RawSocket s(port);
  const auto list = control(s, {{"command", "status"}, {"auth", secret()}});
  EXPECT_EQ(list["ok"], true);
  EXPECT_EQ(list["sessions"][0]["session_id"], 1);
  const auto swap = control(s, {{"command", "swap_source"}, {"session", 1}, {"auth", secret()},
                                {"source", testing_support::airy(0.05, 2.0)}, {"fade_time", 0.5}});
  EXPECT_EQ(swap["ok"], true) << swap.dump();
  good.expect_unharmed();
  // wavebroker ctl reads the file.
  const std::string ctl_out = (dir / "ctl.txt").string();
  EXPECT_EQ(run_to_file({WAVEBROKER_EXE, "ctl", "shutdown", "--port", std::to_string(port),
                         "--secret-file", secret_file.string()}, ctl_out), 0) << slurp(ctl_out);
  EXPECT_EQ(wait_exit(broker), 0);
  broker = -1;
  EXPECT_FALSE(fs::exists(secret_file));  // removed at a clean exit
}

TEST_F(Hostile, BindingBeyondLoopbackKeepsTheSecretInForceAndWarns) {
  start({"--bind", "0.0.0.0"});
  GoodSession good(port);
  RawSocket s(port);
  s.send(protocol::frame(protocol::Control{{{"command", "shutdown"}}}));
  EXPECT_EQ(error_then_close(s).code, ErrorCode::unauthorized);
  EXPECT_THAT(slurp(log.string()), HasSubstr("reachable beyond this machine"));
  good.expect_unharmed();
}

// ---- Slots, disk and log ---------------------------------------------------------------------

TEST_F(Hostile, ControlConnectionsCannotTakeTheSessionSlots) {
  start();
  GoodSession good(port);
  std::vector<std::unique_ptr<RawSocket>> held;
  for (int i = 0; i < 4; ++i) {  // --max-control 4
    held.push_back(std::make_unique<RawSocket>(port));
    EXPECT_EQ(control(*held.back(), {{"command", "status"}, {"auth", secret()}})["ok"], true);
  }
  RawSocket fifth(port);
  fifth.send(protocol::frame(protocol::Control{{{"command", "status"}, {"auth", secret()}}}));
  EXPECT_EQ(error_then_close(fifth).code, ErrorCode::busy);
  client::CouplingClient c(client_options());  // a new session is still served
  EXPECT_NO_THROW(c.connect(testing_support::flume(), testing_support::airy()));
  c.bye();
  good.expect_unharmed();
}

TEST_F(Hostile, SilentConnectionsBeyondThePendingLimitGetBusyAndExpire) {
  start();
  GoodSession good(port);
  std::vector<std::unique_ptr<RawSocket>> silent;
  for (int i = 0; i < 8; ++i) silent.push_back(std::make_unique<RawSocket>(port));  // --max-pending 8
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  RawSocket ninth(port);
  EXPECT_EQ(error_then_close(ninth).code, ErrorCode::busy);
  for (auto& s : silent) EXPECT_EQ(error_then_close(*s).code, ErrorCode::timeout);  // --hello-timeout 2
  client::CouplingClient c(client_options());
  EXPECT_NO_THROW(c.connect(testing_support::flume(), testing_support::airy()));
  c.bye();
  good.expect_unharmed();
}

TEST_F(Hostile, SessionsBeyondMaxSessionsGetBusy) {
  start();
  GoodSession good(port);
  std::vector<std::unique_ptr<client::CouplingClient>> sessions;
  for (int i = 0; i < 5; ++i) {  // the good one and these five: --max-sessions 6
    sessions.push_back(std::make_unique<client::CouplingClient>(client_options()));
    sessions.back()->connect(testing_support::flume(), testing_support::airy());
  }
  const auto e = hello_error(testing_support::airy());
  EXPECT_EQ(e.code, ErrorCode::busy);
  for (auto& s : sessions) s->bye();
  good.expect_unharmed();
}

TEST_F(Hostile, ARecordPastItsBudgetStopsRecordingAndTheSessionIsStillServed) {
  start({"--session-record-max-bytes", "1048576"});
  GoodSession good(port);
  protocol::Scene big = testing_support::flume();
  big.gauge_x.assign(4000, 1.0);  // 4000 gauges: 64 kB of rows a step
  big.gauge_x[0] = 0.0;
  big.gauge_x[1] = 2.4;
  client::CouplingClient c(client_options());
  c.connect(big, testing_support::airy());
  std::vector<double> g(big.gauge_x.size(), 0.0);
  for (int k = 0; k < 40; ++k) ASSERT_NO_THROW(c.step(g)) << k;  // past 1 MiB after 16 steps
  c.bye();
  EXPECT_THAT(slurp(log.string()), HasSubstr("record budget spent"));
  good.expect_unharmed();
}

TEST_F(Hostile, AHugeRejectedHelloGrowsTheLogByLittle) {
  start();
  GoodSession good(port);
  const auto before = fs::file_size(log);
  nlohmann::json source = testing_support::airy();
  source[std::string(600000, 'k')] = 1;  // a 600 kB unknown key
  const auto e = hello_error(source);
  EXPECT_EQ(e.code, ErrorCode::bad_source);
  EXPECT_LT(e.message.size(), 1024u);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_LT(fs::file_size(log) - before, 8192u);
  good.expect_unharmed();
}

// ---- The earlier bad input, each beside the good session -------------------------------------

TEST_F(Hostile, GarbageBytesGetBadMagic) {
  start();
  GoodSession good(port);
  RawSocket s(port);
  s.send(protocol::Bytes(64, 0x5a));
  EXPECT_EQ(error_then_close(s).code, ErrorCode::bad_magic);
  good.expect_unharmed();
}

TEST_F(Hostile, ACorruptChecksumIsRefused) {
  start();
  GoodSession good(port);
  RawSocket s(port);
  auto f = protocol::frame(testing_support::hello());
  f.back() ^= 0x01;
  s.send(f);
  EXPECT_EQ(error_then_close(s).code, ErrorCode::bad_checksum);
  good.expect_unharmed();
}

TEST_F(Hostile, AnOversizeLengthIsRefusedBeforeAnyPayload) {
  start();
  GoodSession good(port);
  RawSocket s(port);
  auto f = protocol::frame(protocol::Bye{"x"});
  const std::uint32_t huge = 0x7fffffff;
  std::memcpy(f.data() + 8, &huge, 4);  // the header's length field (little-endian)
  s.send(protocol::Bytes(f.begin(), f.begin() + 16));
  EXPECT_EQ(error_then_close(s).code, ErrorCode::oversize);
  good.expect_unharmed();
}

TEST_F(Hostile, ASlowlorisIsClosedAtTheHelloDeadline) {
  start();
  GoodSession good(port);
  RawSocket s(port, 10.0);
  const auto f = protocol::frame(testing_support::hello());
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < 14; ++i) {  // one byte every 100 ms, never a whole header
    s.send(protocol::Bytes(f.begin() + i, f.begin() + i + 1));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(error_then_close(s).code, ErrorCode::timeout);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 5.0);
  good.expect_unharmed();
}

TEST_F(Hostile, DeeplyNestedJsonIsRefused) {
  start();
  GoodSession good(port);
  std::string deep = "{\"protocol_version\":2,\"x\":";
  for (int i = 0; i < 100000; ++i) deep += "[";
  protocol::Bytes payload(deep.begin(), deep.end());
  RawSocket s(port);
  s.send(protocol::encode_frame(MessageType::hello, payload));
  EXPECT_EQ(error_then_close(s).code, ErrorCode::bad_payload);
  good.expect_unharmed();
}

TEST_F(Hostile, AClientThatNeverReadsIsClosedAndHarmsNoOne) {
  start({"--idle-timeout", "2"});
  GoodSession good(port);
  RawSocket s(port, 15.0);
  protocol::Bytes burst = protocol::frame(testing_support::hello());
  for (int k = 0; k < 20000; ++k) {
    const auto f = protocol::frame(protocol::StepRequest{static_cast<std::uint64_t>(k), 0.01 * k, 0.01, {0.0, 0.0}, {}});
    burst.insert(burst.end(), f.begin(), f.end());
  }
  std::thread writer([&] {
    try {
      s.send(burst);  // blocks once the broker stops reading; the broker closes it
    } catch (...) {
    }
  });
  std::this_thread::sleep_for(std::chrono::seconds(3));
  good.expect_unharmed();
  s.shutdown_write();
  writer.join();
}

TEST_F(Hostile, AStepBeforeHelloIsBadState) {
  start();
  GoodSession good(port);
  RawSocket s(port);
  s.send(protocol::frame(protocol::StepRequest{0, 0.0, 0.01, {0.0, 0.0}, {}}));
  EXPECT_EQ(error_then_close(s).code, ErrorCode::bad_state);
  good.expect_unharmed();
}

TEST_F(Hostile, ANonFiniteTimeIsRefused) {
  start();
  GoodSession good(port);
  RawSocket s(port);
  s.send(protocol::frame(testing_support::hello()));
  ASSERT_EQ(s.receive()->first.type, MessageType::welcome);
  s.send(protocol::frame(protocol::StepRequest{0, std::nan(""), 0.01, {0.0, 0.0}, {}}));
  EXPECT_EQ(error_then_close(s).code, ErrorCode::non_finite);
  good.expect_unharmed();
}

TEST_F(Hostile, ATruncatedFrameIsAnsweredAndClosed) {
  start();
  GoodSession good(port);
  RawSocket s(port);
  const auto f = protocol::frame(testing_support::hello());
  s.send(protocol::Bytes(f.begin(), f.begin() + 30));
  s.shutdown_write();
  EXPECT_EQ(error_then_close(s).code, ErrorCode::truncated);
  good.expect_unharmed();
}

TEST_F(Hostile, ABrokerKilledMidRecordLeavesAReadableRecord) {
  start({"--flush-interval", "0.2"});
  {
    GoodSession good(port);
    std::this_thread::sleep_for(std::chrono::milliseconds(800));
    kill(broker, SIGKILL);
    wait_exit(broker);
    broker = -1;
  }
  H5::H5File f(record.string(), H5F_ACC_RDONLY);
  EXPECT_GT(f.openDataSet("session_000001/step").getSpace().getSimpleExtentNpoints(), 0);
}

}  // namespace
}  // namespace wavebroker::e2e
