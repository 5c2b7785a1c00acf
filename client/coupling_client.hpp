#pragma once
// The coupling client an SPH solver links to (ours, or anyone's): target wavebroker::client of
// the installed CMake package (find_package(wavebroker)), protocol only (no HDF5, OpenMP, Eigen
// or wave sources). Blocking, one connection. The C API over it: client/wavebroker.h.
//
// Call order:
//   CouplingClient c({.port = 50007});
//   const Welcome& w = c.connect(scene);          // hello -> welcome; w.initial at t_start
//   while (running) {
//     const StepReply& r = c.step(eta_gauge);     // values at t + dt; interpolate across sub-steps
//   }
//   c.bye();
// Every failure throws CouplingError: connection refused or lost, timeout, an error frame from the
// broker (code() gives its ErrorCode), a malformed or inconsistent reply.

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "protocol/codec.hpp"
#include "protocol/messages.hpp"

namespace wavebroker::client {

/// [s] the longest timeout a client takes (one day).
inline constexpr double kMaxTimeout = 86400.0;

struct ClientOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 50007;
  double timeout = 30.0;  ///< [s] for connect and for each reply, in (0, kMaxTimeout]
  std::string client_name = "sph_client";
  std::uint32_t max_payload = 64u << 20;  ///< largest reply accepted [bytes] (broker's own maximum)
};

class CouplingError : public std::runtime_error {
 public:
  explicit CouplingError(const std::string& message,
                         std::optional<protocol::ErrorCode> code = std::nullopt)
      : std::runtime_error(message), code_(code) {}
  /// The broker's error code when the broker sent an error frame.
  std::optional<protocol::ErrorCode> code() const { return code_; }

 private:
  std::optional<protocol::ErrorCode> code_;
};

class CouplingClient {
 public:
  explicit CouplingClient(ClientOptions options);
  ~CouplingClient();
  CouplingClient(const CouplingClient&) = delete;
  CouplingClient& operator=(const CouplingClient&) = delete;

  /// Connects, sends hello (with an optional wave-source spec) and returns the welcome.
  const protocol::Welcome& connect(const protocol::Scene& scene,
                                   const nlohmann::json& source = nullptr);
  /// One coupling step of length dt (default scene.dt_coupling) from the current time, sending
  /// the gauges' measured eta (one per scene.gauge_x) and, two-way, eta_SPH (one per two_way_x).
  const protocol::StepReply& step(std::span<const double> eta_gauge,
                                  std::span<const double> eta_two_way = {}, double dt = 0.0);
  /// Sends a control message ({"command": ...}) and returns the broker's reply body.
  nlohmann::json control(const nlohmann::json& body);
  /// Orderly end: bye, then wait for the broker's bye.
  void bye(const std::string& reason = "done");

  /// The welcome of connect() (session id, source, the values at t_start).
  const protocol::Welcome& welcome() const { return welcome_; }
  double time() const { return t_; }
  std::uint64_t next_step() const { return step_; }
  const protocol::Scene& scene() const { return scene_; }

 private:
  void send(const protocol::Bytes& frame);
  struct Received {
    protocol::FrameHeader header;
    protocol::Bytes payload;
  };
  Received receive();
  [[noreturn]] void unexpected(const Received& r, const char* waiting_for);
  void close_socket();

  ClientOptions options_;
  int fd_ = -1;
  protocol::Scene scene_;
  protocol::Welcome welcome_;
  protocol::StepReply reply_;
  std::uint64_t step_ = 0;
  double t_ = 0.0;
  double t_carry_ = 0.0;  ///< Kahan compensation of t_
};

}  // namespace wavebroker::client
