// End to end: wavebroker and sph_client (and the Python example client) as separate processes on
// a port the broker picks and reports with --port-file; SIGTERM and SIGKILL leave a readable record.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include "support/csv_table.hpp"

#include "client/coupling_client.hpp"
#include "support/frames.hpp"

extern char** environ;

namespace wavebroker {
namespace {

namespace fs = std::filesystem;

pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0) << args[0];
  return pid;
}

/// Runs to completion with stdout (and, with_stderr, stderr too) written to `out`; returns the
/// exit code.
int run_to_file(const std::vector<std::string>& args, const std::string& out,
                bool with_stderr = false);

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run_to_file(const std::vector<std::string>& args, const std::string& out, bool with_stderr) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (with_stderr) posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return wait_exit(pid);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), {}};
}

class TwoProcesses : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("wb_e2e_" + std::to_string(::getpid()) + "_" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::path record = dir / "record.h5";
  pid_t broker = -1;
  std::uint16_t port = 0;

  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override {
    if (broker > 0) {
      kill(broker, SIGKILL);
      wait_exit(broker);
    }
    fs::remove_all(dir);
  }
  void start_broker(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {WAVEBROKER_EXE, "--port", "0", "--port-file",
                                     (dir / "port").string(), "--record", record.string(),
                                     "--log-level", "warn"};
    args.insert(args.end(), extra.begin(), extra.end());
    broker = spawn(args);
    for (int i = 0; i < 500 && !fs::exists(dir / "port"); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::ifstream in(dir / "port");
    ASSERT_TRUE(in >> port) << "broker did not report its port";
  }
  hsize_t recorded_steps(const std::string& group) {
    H5::H5File f(record.string(), H5F_ACC_RDONLY);
    return f.openDataSet(group + "/step").getSpace().getSimpleExtentNpoints();
  }
};

TEST_F(TwoProcesses, SphClientAndPythonClientThenSigterm) {
  start_broker();
  const std::string p = std::to_string(port);
  EXPECT_EQ(wait_exit(spawn({SPH_CLIENT_EXE, "--port", p, "--steps", "250", "--log-level", "warn"})), 0);
  EXPECT_EQ(wait_exit(spawn({PYTHON3_EXE, PYTHON_CLIENT, "--port", p, "--steps", "40"})), 0);
  kill(broker, SIGTERM);
  EXPECT_EQ(wait_exit(broker), 0);
  broker = -1;
  EXPECT_EQ(recorded_steps("/session_000001"), 250u);
  EXPECT_EQ(recorded_steps("/session_000002"), 40u);
}

TEST_F(TwoProcesses, SphClientFailsClearlyWithoutABroker) {
  start_broker();
  kill(broker, SIGTERM);
  wait_exit(broker);
  broker = -1;
  EXPECT_EQ(wait_exit(spawn({SPH_CLIENT_EXE, "--port", std::to_string(port), "--log-level", "off"})), 1);
  EXPECT_EQ(wait_exit(spawn({PYTHON3_EXE, PYTHON_CLIENT, "--port", std::to_string(port)})) != 0, true);
}

TEST_F(TwoProcesses, KilledBrokerLeavesAReadableRecordOfAllButTheLastFlush) {
  start_broker({"--flush-interval", "0.1"});
  client::ClientOptions o;
  o.port = port;
  client::CouplingClient c(o);
  c.connect(testing_support::flume(), testing_support::airy());
  std::vector<double> g(2, 0.0);
  for (int k = 0; k < 300; ++k) c.step(g);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // > flush interval
  for (int k = 0; k < 5; ++k) c.step(g);                        // these may be lost
  kill(broker, SIGKILL);
  wait_exit(broker);
  broker = -1;
  const hsize_t n = recorded_steps("/session_000001");
  EXPECT_GE(n, 300u);
  EXPECT_LE(n, 305u);
}

TEST_F(TwoProcesses, BadCommandLinesAreRefused) {
  EXPECT_NE(wait_exit(spawn({WAVEBROKER_EXE, "--port", "not-a-port"})), 0);
  EXPECT_NE(wait_exit(spawn({WAVEBROKER_EXE, "--port", "0", "--source", "{\"kind\":", "--log-level", "off"})), 0);
  EXPECT_NE(wait_exit(spawn({WAVEBROKER_EXE, "--port", "0", "--bind", "nowhere", "--log-level", "off"})), 0);
  EXPECT_NE(wait_exit(spawn({WAVEBROKER_EXE, "--port", "0", "--record", "/no/such/dir/r.h5", "--log-level", "off"})), 0);
  EXPECT_NE(wait_exit(spawn({SPH_CLIENT_EXE, "--dt", "-1"})), 0);
  // The number checks say what is wrong in plain words (CLI11's own check printed the whole
  // double range with %f, 300 digits).
  const std::string out = (dir / "cli.txt").string();
  EXPECT_NE(run_to_file({SPH_CLIENT_EXE, "--dp", "-1"}, out, true), 0);
  EXPECT_NE(slurp(out).find("--dp: expected a positive number, got -1"), std::string::npos) << slurp(out);
  EXPECT_LT(slurp(out).size(), 200u) << slurp(out);
  EXPECT_NE(run_to_file({SPH_CLIENT_EXE, "--threads", "-1"}, out, true), 0);
  EXPECT_NE(slurp(out).find("--threads"), std::string::npos) << slurp(out);
  EXPECT_NE(run_to_file({WAVEBROKER_EXE, "--fade-time", "-3"}, out, true), 0);
  EXPECT_NE(slurp(out).find("--fade-time: expected a number in [0, 3600], got -3"), std::string::npos)
      << slurp(out);
}

// The rough edges of the command line, each refused or mended with a message a user can act on.
TEST_F(TwoProcesses, CommandLineRoughEdgesAreMended) {
  const std::string out = (dir / "out.txt").string();
  // An invalid default --source is refused at start, with the reason (not at every hello).
  EXPECT_EQ(run_to_file({WAVEBROKER_EXE, "--port", "0", "--source", R"({"kind":"airy","H":0.1})"}, out, true), 1);
  EXPECT_NE(slurp(out).find("--source.T: missing required key"), std::string::npos) << slurp(out);
  EXPECT_EQ(run_to_file({WAVEBROKER_EXE, "--port", "0", "--source", R"({"kind":"airy","H":0.1,"T":1.2,"depth":0.4})"}, out, true), 1);
  EXPECT_NE(slurp(out).find("--source.depth: not allowed"), std::string::npos) << slurp(out);
  // --spec takes a file by its path, not only as @FILE; a syntax error says where.
  const std::string spec = (dir / "spec.json").string();
  std::ofstream(spec) << "{\"kind\": \"airy\",\n \"H\": 0.1, \"T\": 1.2}\n";
  for (const std::string& arg : {spec, "@" + spec}) {
    EXPECT_EQ(run_to_file({WAVEBROKER_EXE, "sample", "--spec", arg, "--depth", "0.4", "--t", "0:0:1"}, out), 0) << arg;
    EXPECT_EQ(slurp(out).substr(0, 8), "t,eta\n0,") << arg;
  }
  std::ofstream(spec) << "{\"kind\": \"airy\",\n \"H\": 0.1,, \"T\": 1.2}\n";
  EXPECT_EQ(run_to_file({WAVEBROKER_EXE, "sample", "--spec", spec, "--depth", "0.4"}, out, true), 1);
  EXPECT_NE(slurp(out).find("spec.json\": not valid JSON near line 2, column 11"), std::string::npos) << slurp(out);
  EXPECT_EQ(run_to_file({WAVEBROKER_EXE, "sample", "--spec", "no_such.json", "--depth", "0.4"}, out, true), 1);
  EXPECT_NE(slurp(out).find("\"no_such.json\" is neither JSON"), std::string::npos) << slurp(out);
  // Numbers in messages in their shortest form, never %f (200060004.000000).
  EXPECT_EQ(run_to_file({WAVEBROKER_EXE, "sample", "--spec", R"({"kind":"airy","H":0.1,"T":1.2,"depth":200060004})",
                         "--depth", "0.4"}, out, true), 1);
  EXPECT_EQ(slurp(out).find(".000000"), std::string::npos) << slurp(out);
  EXPECT_NE(slurp(out).find("200060004"), std::string::npos) << slurp(out);
}

TEST_F(TwoProcesses, SampleSaysWhatTheFnpfModelDid) {
  const std::string out = (dir / "fnpf.txt").string();
  const std::string spec = R"({"kind":"fnpf","x0":-4,"length":12,"dx":0.05,"levels":9,"dt":0.012,
      "generation":{"x_begin":-4,"x_end":-2},"target":{"kind":"airy","H":0.05,"T":1.2}})";
  ASSERT_EQ(run_to_file({WAVEBROKER_EXE, "sample", "--spec", spec, "--depth", "0.4", "--t", "0:0.12:0.06"}, out, true), 0);
  const std::string text = slurp(out);
  EXPECT_NE(text.find("fnpf: 12 steps, "), std::string::npos) << text;  // (0.12 + 2 x 0.012) / 0.012
  EXPECT_NE(text.find(" Laplace solves, GMRES iterations "), std::string::npos) << text;
}

TEST_F(TwoProcesses, CtlListsAndSwapsARunningSession) {
  start_broker();
  client::ClientOptions o;
  o.port = port;
  client::CouplingClient c(o);
  c.connect(testing_support::flume(), testing_support::airy());
  std::vector<double> g(2, 0.0);
  for (int k = 0; k < 50; ++k) c.step(g);
  const std::string p = std::to_string(port), out = (dir / "ctl.txt").string();
  ASSERT_EQ(run_to_file({WAVEBROKER_EXE, "ctl", "status", "--port", p}, out), 0);
  const auto status = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(status["sessions"][0]["step"], 50);
  ASSERT_EQ(run_to_file({WAVEBROKER_EXE, "ctl", "swap", "--port", p, "--session", "1", "--spec",
                         R"({"kind":"stokes5","H":0.08,"T":1.5})", "--fade-time", "0.3"}, out), 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(out))["ok"], true);
  EXPECT_TRUE(c.step(g).flags & protocol::step_flag_crossfade);
  for (int k = 0; k < 40; ++k) c.step(g);
  EXPECT_EQ(c.control({{"command", "status"}})["source"]["kind"], "stokes5");
  // A bad spec is refused with a non-zero exit and the session goes on.
  EXPECT_EQ(run_to_file({WAVEBROKER_EXE, "ctl", "swap", "--port", p, "--session", "1", "--spec",
                         R"({"kind":"stokes5","H":0.08})"}, out), 2);  // 2: the broker said no
  EXPECT_NE(slurp(out).find("control.source.T: missing"), std::string::npos) << slurp(out);
  EXPECT_NO_THROW(c.step(g));
  c.bye();
  kill(broker, SIGTERM);
  EXPECT_EQ(wait_exit(broker), 0);
  broker = -1;
  // The record shows when the swap began and ended.
  H5::H5File f(record.string(), H5F_ACC_RDONLY);
  H5::DataSet events = f.openDataSet("/session_000001/events");
  std::vector<char*> text(static_cast<std::size_t>(events.getSpace().getSimpleExtentNpoints()));
  H5::StrType str(H5::PredType::C_S1, H5T_VARIABLE);
  events.read(text.data(), str);
  std::string all;
  for (char* line : text) all += std::string(line) + "\n";
  H5Dvlen_reclaim(str.getId(), events.getSpace().getId(), H5P_DEFAULT, text.data());
  EXPECT_NE(all.find("t=0.5 swap_source"), std::string::npos) << all;
  EXPECT_NE(all.find("cross-fade finished"), std::string::npos) << all;
}

TEST_F(TwoProcesses, SamplePrintsCsvWithNegativeLevelsInBothForms) {
  const std::string out = (dir / "sample.csv").string();
  for (const char* z : {"--z=-0.4,0,0.06", "--z"}) {
    std::vector<std::string> args = {WAVEBROKER_EXE, "sample", "--spec", R"({"kind":"stokes5","H":0.1,"T":1.2})",
                                     "--depth", "0.4", "--t", "0:1:0.5"};
    args.push_back(z);
    if (std::string(z) == "--z") args.push_back("-0.4,0,0.06");
    ASSERT_EQ(run_to_file(args, out), 0);
    std::istringstream csv(slurp(out));
    std::string header, row0;
    std::getline(csv, header);
    std::getline(csv, row0);
    EXPECT_EQ(header, "t,eta,u@-0.4,u@0,u@0.06,w@-0.4,w@0,w@0.06");
    // t = 0: crest at x = 0 (0.0574 m, below the 0.06 m level, which is left empty); u at the bed
    // under the crest 0.1564 m/s (Stokes-5 reference, tests/wave_sources/test_stokes.cpp).
    EXPECT_EQ(row0.substr(0, 15), "0,0.05742096581");
    EXPECT_NE(row0.find(",0.1563568793,"), std::string::npos) << row0;
    EXPECT_NE(row0.find(",,"), std::string::npos) << row0;
  }
  EXPECT_EQ(run_to_file({WAVEBROKER_EXE, "--log-level", "off", "sample", "--spec", R"({"kind":"airy","H":0.1})", "--depth", "0.4"}, out), 1);
}

// RMS of eta - target at gauge `name` over t_wg in [t0, t1], from the client's gauges.csv.
double rms_error(const std::string& csv, const std::string& name, double t0, double t1, int* n) {
  const auto table = testing_support::read_csv_table(csv);
  const std::size_t t = table.index("t_wg"), e = table.index("eta_" + name),
                    g = table.index("target_" + name);
  EXPECT_EQ(table.unit("eta_" + name), "m");
  double sum = 0.0;
  *n = 0;
  for (const auto& r : table.rows) {
    if (!(r[t] >= t0 && r[t] <= t1) || std::isnan(r[e])) continue;
    sum += (r[e] - r[g]) * (r[e] - r[g]);
    ++*n;
  }
  return *n ? std::sqrt(sum / *n) : NAN;
}

// The coupled SPH flume end to end (the open-boundary issue): the real SPH solver with an inlet
// and an outlet fed by the broker's default wave (Stokes 5th, H = 0.1 m, T = 1.2 s, d = 0.4 m,
// 2-period ramp) with active absorption, a 2 m domain (one wavelength) at a coarse dp = 0.025 m
// (H/dp = 4), 5 s, with the default physics. The gauges must
// follow the target wave once it has arrived.
TEST_F(TwoProcesses, CoupledSphFlumeFollowsTheTargetWave) {
  start_broker();
  const std::string case_path = (dir / "flume.json").string();
  {
    std::ofstream f(case_path);
    f << R"({"name": "flume_e2e", "dp": 0.025,
      "time": {"t_end": 5.0},
      "geometry": {"fluid": [{"shape": "box", "lower": [0, 0], "upper": [2, 0.4]}],
                   "walls": [{"shape": "line", "points": [[-0.4, 0], [2.4, 0]], "layers": 4}]},
      "coupling": {"depth": 0.4, "inlet_x": 0, "outlet_x": 2, "dt": 0.01, "gauges_x": [1.0],
                   "absorption": true},
      "output": {"gauges_every": 0.02, "diagnostics_every": 0.1, "progress_every": 0}})";
  }
  const fs::path out = dir / "out";
  const std::string log = (dir / "client.log").string();
  EXPECT_EQ(run_to_file({SPH_CLIENT_EXE, "--case", case_path, "--out", out.string(), "--port",
                         std::to_string(port), "--log-level", "info"},
                        log, true),
            0);
  // Once per period of the source (T = 1.2 s) the client logs its fluid balance; nothing lost.
  // The run folder keeps the client's log too.
  const std::string text = slurp(log);
  EXPECT_EQ(slurp((out / "client.log").string()), text.substr(text.size() - slurp((out / "client.log").string()).size()));
  EXPECT_NE(slurp((out / "client.log").string()).find("done: t = 5.0000 s"), std::string::npos);
  std::size_t balances = 0;
  for (std::size_t at = text.find("balance at t = "); at != std::string::npos;
       at = text.find("balance at t = ", at + 1)) {
    ++balances;
    const std::string line = text.substr(at, text.find('\n', at) - at);
    EXPECT_NE(line.find("lost 0, left the domain 0"), std::string::npos) << line;
  }
  EXPECT_EQ(balances, 4u) << text;  // t = 1.2, 2.4, 3.6, 4.8 s
  // Tolerances: measured 0.098 H at WG_in, 0.061 H at x = 1 m, 0.071 H at WG_out with the default
  // physics (the run is deterministic: the solver is bit-identical across thread counts); about
  // twice that.
  constexpr double kH = 0.1, TOL_IN = 0.2, TOL_MID = 0.15;
  int n_in = 0, n_mid = 0, n_out = 0;
  const std::string csv = (out / "gauges.csv").string();
  // The ramp ends at 2.4 s; the wave reaches x = 1 m about 0.8 s later (group velocity).
  const double in = rms_error(csv, "WG_in", 3.4, 5.0, &n_in);
  const double mid = rms_error(csv, "G1", 3.4, 5.0, &n_mid);
  const double wg_out = rms_error(csv, "WG_out", 3.4, 5.0, &n_out);
  std::printf("coupled flume, RMS(eta - target) / H over 3.4-5 s: WG_in %.3f (%d), x = 1 m %.3f "
              "(%d), WG_out %.3f (%d)\n", in / kH, n_in, mid / kH, n_mid, wg_out / kH, n_out);
  EXPECT_GT(n_in, 50);
  EXPECT_GT(n_mid, 50);
  EXPECT_LT(in, TOL_IN * kH);
  EXPECT_LT(mid, TOL_MID * kH);
  EXPECT_LT(wg_out, TOL_MID * kH);
  // The broker's record has the live checks and the absorption corrections.
  kill(broker, SIGTERM);
  EXPECT_EQ(wait_exit(broker), 0);
  broker = -1;
  H5::H5File f(record.string(), H5F_ACC_RDONLY);
  EXPECT_TRUE(f.nameExists("session_000001/checks"));
  EXPECT_TRUE(f.nameExists("session_000001/du_in"));
}

}  // namespace
}  // namespace wavebroker
