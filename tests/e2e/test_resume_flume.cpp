// The coupled SPH flume survives its broker (label "long"): sph_client runs the flume while the
// broker is SIGKILLed mid-run and restarted with --resume; the client reconnects, takes its
// session up again, and its gauges are those of an uninterrupted run, byte for byte.

#include <chrono>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "e2e/resume_fixture.hpp"

namespace wavebroker::e2e {
namespace {

constexpr const char* kCase = R"({"name": "flume_resume", "dp": 0.025,
  "time": {"t_end": 3.0},
  "geometry": {"fluid": [{"shape": "box", "lower": [0, 0], "upper": [2, 0.4]}],
               "walls": [{"shape": "line", "points": [[-0.4, 0], [2.4, 0]], "layers": 4}]},
  "coupling": {"depth": 0.4, "inlet_x": 0, "outlet_x": 2, "dt": 0.01, "gauges_x": [1.0],
               "absorption": true},
  "output": {"gauges_every": 0.02, "diagnostics_every": 0.1, "progress_every": 0}})";

TEST_F(Resume, AFlumeRunSurvivesItsBrokerAndKeepsTheGaugesOfAnUninterruptedRun) {
  const std::string case_path = (dir / "flume.json").string();
  std::ofstream(case_path) << kCase;
  auto client_args = [&](const std::string& out) {
    return std::vector<std::string>{SPH_CLIENT_EXE, "--case", case_path, "--out", (dir / out).string(),
                                    "--port", std::to_string(port), "--threads", "1", "--log-level", "info"};
  };
  start("a.h5");
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run_to_file(client_args("a"), (dir / "a.log").string(), true), 0) << slurp((dir / "a.log").string());
  const double uninterrupted = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  kill_broker();

  port = 0;
  start("b0.h5");
  const pid_t client = spawn_to_file(client_args("b"), (dir / "b.log").string(), true);
  std::this_thread::sleep_for(std::chrono::duration<double>(0.4 * uninterrupted));  // mid-run
  kill_broker();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the client finds it gone
  start("b1.h5", {"--resume", (dir / "b0.h5").string()});
  EXPECT_EQ(wait_exit(client), 0) << slurp((dir / "b.log").string());
  const std::string log = slurp((dir / "b.log").string());
  EXPECT_NE(log.find("up again at step"), std::string::npos) << log;
  const std::string a = slurp((dir / "a" / "gauges.csv").string());
  const std::string b = slurp((dir / "b" / "gauges.csv").string());
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "the gauges differ from the uninterrupted run's";
}

}  // namespace
}  // namespace wavebroker::e2e
