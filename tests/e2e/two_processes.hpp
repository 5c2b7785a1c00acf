#pragma once
// The e2e tests' fixture: wavebroker and sph_client started as processes on a port the broker
// picks and reports with --port-file, in a temporary folder per test.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <H5Cpp.h>
#include <gtest/gtest.h>

extern char** environ;

namespace wavebroker::e2e {

namespace fs = std::filesystem;

inline pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0) << args[0];
  return pid;
}

/// Runs to completion with stdout (and, with_stderr, stderr too) written to `out`; returns the
/// exit code.
inline int run_to_file(const std::vector<std::string>& args, const std::string& out,
                       bool with_stderr = false);

inline int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Starts the program with stdout (and, with_stderr, stderr too) written to `out`.
inline pid_t spawn_to_file(const std::vector<std::string>& args, const std::string& out, bool with_stderr) {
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
  return pid;
}

inline int run_to_file(const std::vector<std::string>& args, const std::string& out, bool with_stderr) {
  return wait_exit(spawn_to_file(args, out, with_stderr));
}

inline std::string slurp(const std::string& path) {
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

}  // namespace wavebroker::e2e
