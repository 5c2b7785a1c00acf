// End to end: wavebroker and sph_client (and the Python example client) as separate processes on
// a port the broker picks and reports with --port-file; SIGTERM and SIGKILL leave a readable record.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include "client/coupling_client.hpp"
#include "e2e/two_processes.hpp"
#include "support/frames.hpp"

namespace wavebroker {
namespace {

using namespace e2e;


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
  // A sample span that is not finite, or that would print without end, is refused.
  const std::string airy = R"({"kind":"airy","H":0.1,"T":1.2})";
  EXPECT_EQ(run_to_file({WAVEBROKER_EXE, "sample", "--spec", airy, "--depth", "0.4", "--t", "0:inf:0.1"}, out, true), 1);
  EXPECT_NE(slurp(out).find("--t: expected T0:T1:DT, finite"), std::string::npos) << slurp(out);
  EXPECT_EQ(run_to_file({WAVEBROKER_EXE, "sample", "--spec", airy, "--depth", "0.4", "--t", "0:1e9:1e-3"}, out, true), 1);
  EXPECT_NE(slurp(out).find("gives more than 10000000 rows"), std::string::npos) << slurp(out);
  EXPECT_NE(run_to_file({WAVEBROKER_EXE, "ctl", "status", "--timeout", "0"}, out, true), 0);
  EXPECT_NE(slurp(out).find("--timeout: expected a number in [0.001, 3600], got 0"), std::string::npos) << slurp(out);
  EXPECT_NE(run_to_file({WAVEBROKER_EXE, "ctl", "swap", "--session", "1", "--spec", airy, "--fade-time", "-1"}, out, true), 0);
  EXPECT_NE(slurp(out).find("--fade-time: expected a number in [0, 3600], got -1"), std::string::npos) << slurp(out);
  // A flag of one mode is refused in the other rather than ignored.
  const std::string case_path = WAVEBROKER_ROOT_DIR "/examples/dambreak_2d/case.json";
  EXPECT_EQ(run_to_file({SPH_CLIENT_EXE, "--case", case_path, "--out", (dir / "db").string(), "--steps", "5"}, out, true), 1);
  EXPECT_NE(slurp(out).find("--steps is for the protocol stand-in (without --case)"), std::string::npos) << slurp(out);
  EXPECT_EQ(run_to_file({SPH_CLIENT_EXE, "--t-end", "1"}, out, true), 1);
  EXPECT_NE(slurp(out).find("--t-end is for --case runs"), std::string::npos) << slurp(out);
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


}  // namespace
}  // namespace wavebroker
