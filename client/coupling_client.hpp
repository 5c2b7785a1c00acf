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
//
// With reconnect_for > 0 a step that finds the broker gone (the connection lost, or the broker's
// bye "shutdown") does not fail at once: the client connects again with back-off (0.2 s doubling
// to 5 s) for up to reconnect_for seconds, takes its session up again (hello.resume, PROTOCOL.md
// §8 "Resuming": the broker must have been restarted with --resume), sends again the steps the
// broker's record had not kept (it keeps the last resume_window requests for that) and goes on.
// The caller sees one slower step.

#include <cstdint>
#include <deque>
#include <functional>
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
  double reconnect_for = 0.0;        ///< [s] to get a lost broker back and resume (0: fail at once)
  std::size_t resume_window = 20000;  ///< step requests kept to send again after a resume
  /// Told of each reconnection attempt and resume (may be empty).
  std::function<void(const std::string&)> on_reconnect;
};

class CouplingError : public std::runtime_error {
 public:
  explicit CouplingError(const std::string& message,
                         std::optional<protocol::ErrorCode> code = std::nullopt, bool lost = false)
      : std::runtime_error(message), code_(code), lost_(lost) {}
  /// The broker's error code when the broker sent an error frame.
  std::optional<protocol::ErrorCode> code() const { return code_; }
  /// The broker went away (connection refused, lost or silent, or its bye "shutdown").
  bool broker_lost() const { return lost_; }

 private:
  std::optional<protocol::ErrorCode> code_;
  bool lost_ = false;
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

  /// The welcome of connect() (session id, source, the values at t_start), or of the last resume.
  const protocol::Welcome& welcome() const { return welcome_; }
  double time() const { return t_; }
  std::uint64_t next_step() const { return step_; }
  const protocol::Scene& scene() const { return scene_; }
  /// ClientOptions::reconnect_for from now on, in [0, kMaxTimeout] (else CouplingError).
  void set_reconnect_for(double seconds);
  /// How many times the session was taken up again after the broker was lost.
  int resumes() const { return resumes_; }

 private:
  void open_socket();
  void exchange(const protocol::StepRequest& req);
  void resume(const std::string& why);
  void take_up();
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
  nlohmann::json source_;                  ///< the hello's spec, sent again on a resume
  std::deque<protocol::StepRequest> sent_;  ///< the last resume_window requests
  int resumes_ = 0;
  std::uint64_t step_ = 0;
  double t_ = 0.0;
  double t_carry_ = 0.0;  ///< Kahan compensation of t_
};

}  // namespace wavebroker::client
