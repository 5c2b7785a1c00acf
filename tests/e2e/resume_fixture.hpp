#pragma once
// The resume tests' fixture: brokers as processes that keep one port across restarts, so that a
// client reconnects to the restarted one (--resume), and their records in a folder per test.

#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include "client/coupling_client.hpp"
#include "e2e/two_processes.hpp"

namespace wavebroker::e2e {

class Resume : public ::testing::Test {
public:
  fs::path dir = fs::temp_directory_path() / ("wb_resume_" + std::to_string(::getpid()) + "_" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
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
  /// A broker recording to `record`; port 0 the first time, then the same port again.
  void start(const std::string& record, std::vector<std::string> extra = {}) {
    const fs::path port_file = dir / ("port_" + record);
    fs::remove(port_file);
    std::vector<std::string> args = {WAVEBROKER_EXE, "--port", std::to_string(port), "--port-file",
                                     port_file.string(), "--record", (dir / record).string(),
                                     "--flush-interval", "0.1", "--log-level", "warn",
                                     "--secret-file", (dir / "secret").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    broker = spawn(args);
    for (int i = 0; i < 500 && !fs::exists(port_file); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::ifstream in(port_file);
    ASSERT_TRUE(in >> port) << "broker did not start";
  }
  void kill_broker() {
    kill(broker, SIGKILL);
    wait_exit(broker);
    broker = -1;
  }
  client::ClientOptions options(double reconnect_for) {
    client::ClientOptions o;
    o.port = port;
    o.timeout = 10.0;
    o.reconnect_for = reconnect_for;
    return o;
  }
  std::vector<std::uint64_t> recorded(const std::string& record, const std::string& group) {
    H5::H5File f((dir / record).string(), H5F_ACC_RDONLY);
    H5::DataSet ds = f.openDataSet(group + "/step");
    std::vector<std::uint64_t> v(static_cast<std::size_t>(ds.getSpace().getSimpleExtentNpoints()));
    if (!v.empty()) ds.read(v.data(), H5::PredType::NATIVE_UINT64);
    return v;
  }
};

}  // namespace wavebroker::e2e
