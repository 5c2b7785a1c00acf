// One session of the soak (bench/soak.py): steps a coupled flume scene against the broker at a
// set pace until SIGTERM, reconnecting and resuming when the broker is lost; then bye. Prints one
// JSON line: {"steps": N, "resumes": R, "error": "..."} (error empty when it ended by SIGTERM).
//   soak_client --port P [--rate STEPS_PER_S] [--seed S] [--reconnect-for S] [--source JSON]

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <iostream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "client/coupling_client.hpp"

namespace {

std::atomic<bool> stop{false};

wavebroker::protocol::Scene scene() {
  wavebroker::protocol::Scene s;
  s.depth = 0.4;
  s.dp = 0.04;
  s.dt_coupling = 0.02;
  std::vector<double> levels;
  for (double z = -0.38; z <= 0.2; z += 0.04) levels.push_back(z);
  s.inlet = {0.0, levels};
  s.outlet = {2.4, levels};
  s.gauge_x = {0.32, 2.08};
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::uint16_t port = 50007;
  double rate = 20.0, reconnect_for = 120.0;
  unsigned seed = 1;
  nlohmann::json source = {{"kind", "stokes5"}, {"H", 0.1}, {"T", 1.2}};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--port") port = static_cast<std::uint16_t>(std::stoi(v));
    else if (a == "--rate") rate = std::stod(v);
    else if (a == "--seed") seed = static_cast<unsigned>(std::stoul(v));
    else if (a == "--reconnect-for") reconnect_for = std::stod(v);
    else if (a == "--source") source = nlohmann::json::parse(v);
    else {
      std::cerr << "soak_client: unknown option " << a << "\n";
      return 2;
    }
  }
  std::signal(SIGTERM, [](int) { stop = true; });
  wavebroker::client::ClientOptions o;
  o.port = port;
  o.timeout = 30.0;
  o.reconnect_for = reconnect_for;
  o.client_name = "soak_" + std::to_string(seed);
  wavebroker::client::CouplingClient c(o);
  std::string error;
  try {
    c.connect(scene(), source);
    const auto period = std::chrono::duration<double>(1.0 / rate);
    auto next = std::chrono::steady_clock::now();
    while (!stop) {
      const double k = static_cast<double>(c.next_step());
      const double g[2] = {0.02 * std::sin(0.05 * k + seed), 0.015 * std::cos(0.045 * k + seed)};
      c.step(g);
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
    c.bye("soak over");
  } catch (const std::exception& e) {
    error = e.what();
  }
  std::cout << nlohmann::json{{"steps", c.next_step()}, {"resumes", c.resumes()}, {"error", error},
                              {"session_id", c.welcome().session_id}}.dump()
            << std::endl;
  return error.empty() ? 0 : 1;
}
