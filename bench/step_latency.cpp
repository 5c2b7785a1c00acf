// Step-exchange benchmark over loopback. Prints a markdown table (docs/results/benchmarks.md keeps it).
//
//  1. Round trip of one coupling step (64 inlet + 64 outlet levels, 2 gauges): p50/p99/mean,
//     for the broker and, as the baseline in the same run, for a bare echo server that answers
//     frames of the same sizes without doing anything (TCP + kernel cost only).
//  2. Broker-side work per step (decode, sample the source, encode; record on and off), measured
//     on SessionLogic directly, as a share of the round trip and of representative SPH steps.
//  3. Steps per second one broker sustains with 1, 4 and 16 concurrent clients.
// Usage: bench_step_latency [steps=20000] [seconds_per_throughput_run=2]

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <thread>
#include <utility>

#include <boost/asio.hpp>
#include <spdlog/spdlog.h>

#include "protocol/codec.hpp"
#include "server/broker.hpp"
#include "server/embedded_broker.hpp"
#include "server/recorder.hpp"
#include "server/session_logic.hpp"
#include "client/coupling_client.hpp"

namespace {

using namespace wavebroker;
using Clock = std::chrono::steady_clock;

constexpr int kLevels = 64;

protocol::Scene bench_scene() {
  protocol::Scene s;
  s.depth = 0.4;
  s.dp = 0.4 / kLevels;
  s.dt_coupling = 0.001;
  for (int i = 0; i < kLevels; ++i) s.inlet.z.push_back(-0.4 + (i + 0.5) * s.dp);
  s.inlet.x = 0.0;
  s.outlet = {2.0, s.inlet.z};
  s.gauge_x = {0.05, 1.95};
  return s;
}

const nlohmann::json kSource = {{"kind", "airy"}, {"H", 0.1}, {"T", 1.2}};

struct Stats {
  double p50, p99, mean;
};

Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  return {v[v.size() / 2], v[static_cast<std::size_t>(0.99 * v.size())], sum / v.size()};
}

// ---- baseline: an echo server answering each request frame with a reply-sized frame --------

class EchoServer {
 public:
  EchoServer() {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    ::listen(listen_fd_, 4);
    socklen_t len = sizeof a;
    ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { serve(); });
  }
  ~EchoServer() {
    thread_.join();
    ::close(listen_fd_);
  }
  std::uint16_t port() const { return port_; }

 private:
  void serve() {
    const int fd = ::accept(listen_fd_, nullptr, nullptr);
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    protocol::StepReply r;
    r.values.u_in.assign(kLevels, 0.1);
    r.values.u_out.assign(kLevels, 0.1);
    r.values.eta_target.assign(2, 0.0);
    const protocol::Bytes reply = protocol::frame(r);
    std::vector<std::uint8_t> buf(protocol::kHeaderSize + protocol::step_request_size(2, 0));
    while (true) {
      std::size_t got = 0;
      while (got < buf.size()) {
        const ssize_t n = ::recv(fd, buf.data() + got, buf.size() - got, 0);
        if (n <= 0) {
          ::close(fd);
          return;
        }
        got += n;
      }
      ::send(fd, reply.data(), reply.size(), MSG_NOSIGNAL);
    }
  }
  int listen_fd_;
  std::uint16_t port_;
  std::thread thread_;
};

std::vector<double> echo_round_trips(int steps) {
  EchoServer echo;
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(echo.port());
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  const protocol::Bytes req = protocol::frame(protocol::StepRequest{0, 0.0, 0.001, {0.0, 0.0}, {}});
  std::vector<std::uint8_t> buf(protocol::kHeaderSize + protocol::step_reply_size(kLevels, kLevels, 2));
  std::vector<double> rtt;
  rtt.reserve(steps);
  for (int k = 0; k < steps; ++k) {
    const auto t0 = Clock::now();
    ::send(fd, req.data(), req.size(), MSG_NOSIGNAL);
    std::size_t got = 0;
    while (got < buf.size()) got += std::max<ssize_t>(0, ::recv(fd, buf.data() + got, buf.size() - got, 0));
    rtt.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  ::close(fd);
  return rtt;
}

// ---- the broker ---------------------------------------------------------------------------

server::BrokerOptions bench_options(std::string record = {}) {
  server::BrokerOptions o;
  o.port = 0;
  o.record_path = std::move(record);
  return o;
}

std::vector<double> broker_round_trips(std::uint16_t port, int steps) {
  client::ClientOptions o;
  o.port = port;
  client::CouplingClient c(o);
  c.connect(bench_scene(), kSource);
  std::vector<double> g(2, 0.0), rtt;
  rtt.reserve(steps);
  for (int k = 0; k < steps; ++k) {
    const auto t0 = Clock::now();
    c.step(g);
    rtt.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  c.bye();
  return rtt;
}

double session_logic_us(int steps, server::Recorder* recorder, const nlohmann::json& source = kSource) {
  server::SessionConfig cfg;
  cfg.default_source = source;
  cfg.recorder = recorder;
  server::SessionLogic logic(1, cfg);
  auto feed = [&logic](const protocol::Bytes& f) {
    const auto v = protocol::next_frame(f);
    return logic.on_frame(v->header, v->payload);
  };
  const server::Outcome hello =
      feed(protocol::frame(protocol::Hello{protocol::kProtocolVersion, "bench", bench_scene(), source}));
  if (hello.frames.empty() || protocol::next_frame(hello.frames[0])->header.type != protocol::MessageType::welcome) {
    std::fprintf(stderr, "bench: the session refused the hello; nothing measured\n");
    std::exit(1);
  }
  const auto t0 = Clock::now();
  double t = 0.0;
  for (int k = 0; k < steps; ++k) {
    feed(protocol::frame(protocol::StepRequest{static_cast<std::uint64_t>(k), t, 0.001, {0.0, 0.0}, {}}));
    t += 0.001;
    if (recorder && k % 1000 == 999) recorder->flush();  // as the broker's flush timer would
  }
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / steps;
}

double throughput(std::uint16_t port, int clients, double seconds) {
  std::atomic<long> total{0};
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  for (int i = 0; i < clients; ++i) {
    threads.emplace_back([&] {
      client::ClientOptions o;
      o.port = port;
      client::CouplingClient c(o);
      c.connect(bench_scene(), kSource);
      std::vector<double> g(2, 0.0);
      long n = 0;
      while (!stop) {
        c.step(g);
        ++n;
      }
      c.bye();
      total += n;
    });
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  stop = true;
  for (auto& t : threads) t.join();
  return total / seconds;
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::warn);
  const int steps = argc > 1 ? std::atoi(argv[1]) : 20000;
  const double seconds = argc > 2 ? std::atof(argv[2]) : 2.0;
  const auto hw = std::thread::hardware_concurrency();

  std::printf("# Step exchange over loopback (%d inlet + %d outlet levels, 2 gauges; %d steps; %u cores)\n\n",
              kLevels, kLevels, steps, hw);
  const Stats echo = stats(echo_round_trips(steps));
  Stats broker{}, broker_rec{};
  const std::string rec = (std::filesystem::temp_directory_path() / "wb_bench_record.h5").string();
  {
    server::EmbeddedBroker b(bench_options());
    broker_round_trips(b.port(), 1000);  // warm-up
    broker = stats(broker_round_trips(b.port(), steps));
  }
  {
    server::EmbeddedBroker b(bench_options(rec));
    broker_rec = stats(broker_round_trips(b.port(), steps));
  }
  std::printf("| round trip | p50 [µs] | p99 [µs] | mean [µs] |\n|---|---:|---:|---:|\n");
  std::printf("| bare echo server (baseline: TCP only) | %.1f | %.1f | %.1f |\n", echo.p50, echo.p99, echo.mean);
  std::printf("| wavebroker, no record | %.1f | %.1f | %.1f |\n", broker.p50, broker.p99, broker.mean);
  std::printf("| wavebroker, HDF5 record | %.1f | %.1f | %.1f |\n", broker_rec.p50, broker_rec.p99, broker_rec.mean);
  std::printf("\nbroker p50 / echo p50 = %.2f (target: p50 under 50 µs)\n\n", broker.p50 / echo.p50);

  const double logic = session_logic_us(steps, nullptr);
  double logic_rec = 0.0;
  {
    server::Recorder r(rec);
    logic_rec = session_logic_us(steps, &r);
  }
  std::filesystem::remove(rec);
  std::printf("| broker work per step (decode + sample + encode) | µs | share of p50 round trip | share of a 1 ms SPH step | of a 10 ms step |\n");
  std::printf("|---|---:|---:|---:|---:|\n");
  std::printf("| no record | %.2f | %.0f %% | %.2f %% | %.3f %% |\n", logic, 100 * logic / broker.p50,
              100 * logic / 1000.0, 100 * logic / 10000.0);
  std::printf("| HDF5 record | %.2f | %.0f %% | %.2f %% | %.3f %% |\n", logic_rec,
              100 * logic_rec / broker_rec.p50, 100 * logic_rec / 1000.0, 100 * logic_rec / 10000.0);
  std::printf("\nwhole round trip (p50, no record) as a share of an SPH step: %.1f %% of 1 ms, %.2f %% of 10 ms\n\n",
              100 * broker.p50 / (1000 + broker.p50), 100 * broker.p50 / (10000 + broker.p50));

  std::printf("| wave source (64 + 64 levels, 2 gauges) | broker work per step [µs] |\n|---|---:|\n");
  const std::vector<std::pair<const char*, nlohmann::json>> kinds = {
      {"airy", kSource},
      {"stokes5", {{"kind", "stokes5"}, {"H", 0.1}, {"T", 1.2}}},
      {"streamfunction N=20", {{"kind", "streamfunction"}, {"H", 0.1}, {"T", 1.2}}},
      {"irregular JONSWAP, 256 components", {{"kind", "irregular"}, {"Hs", 0.08}, {"Tp", 1.2}}},
      {"fnpf (examples/fnpf_flume: 401 x 9 nodes, dt 0.012 s = 12 coupling steps)",
       {{"kind", "fnpf"}, {"length", 20.0}, {"dx", 0.05}, {"levels", 9}, {"dt", 0.012},
        {"generation", {{"x_begin", 0.0}, {"x_end", 4.0}}},
        {"absorption", {{"x_begin", 14.0}, {"x_end", 20.0}}},
        {"target", {{"kind", "streamfunction"}, {"H", 0.1}, {"T", 1.2}, {"N", 32}}}}},
  };
  for (const auto& [name, spec] : kinds) {
    std::printf("| %s | %.2f |\n", name, session_logic_us(steps / 4, nullptr, spec));
  }
  std::printf("\n");

  std::printf("| concurrent clients | steps/s (all sessions) | steps/s per session |\n|---:|---:|---:|\n");
  for (int n : {1, 4, 16}) {
    server::EmbeddedBroker b(bench_options());
    const double sps = throughput(b.port(), n, seconds);
    std::printf("| %d | %.0f | %.0f |\n", n, sps, sps / n);
  }
  return 0;
}
