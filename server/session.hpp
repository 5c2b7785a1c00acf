#pragma once
// One client connection, served asynchronously on the broker's io_context (Asio chat-server
// shape): read a 16-byte header, validate it, read exactly its payload, hand the frame to
// SessionLogic, queue the reply. One write in flight at a time. A connection without hello is
// closed hello_timeout after it connected; a ready session idle_timeout after its last frame, by
// a deadline timer that is armed once and re-armed only when it fires early (each frame just
// stamps the time it arrived), so the per-step path does no timer work. Handlers check
// error_code first and never throw. Work that SessionLogic defers (Outcome::work) runs on the
// broker's worker; the session reads nothing more until it is finished, and no deadline runs
// out meanwhile.

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>

#include <utility>  // before Asio: Boost 1.74 Asio uses std::exchange without including it

#include <boost/asio.hpp>

#include "protocol/frame.hpp"
#include "server/session_logic.hpp"

namespace wavebroker::server {

struct SessionLimits {
  double hello_timeout = 10.0;  ///< [s] from accept to hello, whatever else arrives meanwhile
  double idle_timeout = 60.0;   ///< [s] between two frames once the session is ready
  std::uint32_t max_payload = protocol::kDefaultMaxPayload;
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  using Closed = std::function<void(std::uint64_t id)>;
  using ShutdownRequest = std::function<void()>;

  Session(boost::asio::ip::tcp::socket socket, std::unique_ptr<SessionLogic> logic,
          SessionLimits limits, Closed on_closed, ShutdownRequest on_shutdown,
          boost::asio::any_io_executor worker);

  void start();
  /// Broker shutdown: send bye, then close once it is written.
  void shutdown();
  /// Closes at once, without a goodbye (the broker is being destroyed, its worker stopped and
  /// joined: no deferred work runs any more). Idempotent.
  void abort(const char* why) {
    working_ = false;
    close(why);
  }
  std::uint64_t id() const { return logic_->id(); }
  /// A control addressed to this session from another connection (see SessionLogic).
  ControlJob control(const nlohmann::json& body) { return logic_->local_control(body); }
  nlohmann::json summary() const { return logic_->summary(); }
  bool closed() const { return closed_; }

 private:
  void read_header();
  void on_header(const boost::system::error_code& ec, std::size_t n);
  void on_payload(const boost::system::error_code& ec, std::size_t n);
  void apply(Outcome outcome);
  void start_work(Work work);
  void read_on();
  void send(protocol::Bytes frame);
  void write_next();
  void arm_timer(std::chrono::steady_clock::duration after);
  void on_timer();
  double limit() const;
  void close(const char* why);
  void truncated(const std::string& what);

  boost::asio::ip::tcp::socket socket_;
  boost::asio::steady_timer timer_;
  std::unique_ptr<SessionLogic> logic_;
  SessionLimits limits_;
  Closed on_closed_;
  ShutdownRequest on_shutdown_;
  boost::asio::any_io_executor worker_;
  std::array<std::uint8_t, protocol::kHeaderSize> header_bytes_{};
  protocol::FrameHeader header_{};
  std::vector<std::uint8_t> payload_;
  std::deque<protocol::Bytes> write_queue_;
  std::chrono::steady_clock::time_point connected_, last_frame_;
  bool close_after_write_ = false;
  bool read_paused_ = false;  ///< next read waits until the write queue drains
  bool closed_ = false;
  bool working_ = false;       ///< deferred work is running on the worker
  std::string finish_after_work_;  ///< closed while working: why, for logic_->finish afterwards
};

}  // namespace wavebroker::server
