#pragma once
// The listener: accepts TCP connections, gives each its own Session (own state, own source),
// flushes the HDF5 record periodically, and shuts everything down on SIGINT/SIGTERM or on a
// client's shutdown command: stop accepting, send bye to every session, flush and close the
// record, let io_context::run() return.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <utility>  // before Asio: Boost 1.74 Asio uses std::exchange without including it

#include <boost/asio.hpp>
#include <nlohmann/json.hpp>

#include "server/recorder.hpp"
#include "server/resume_record.hpp"
#include "server/session.hpp"

namespace wavebroker::server {

/// The broker's name and version, as welcome.broker and status say it.
inline constexpr const char* kBrokerName = "wavebroker " WAVEBROKER_VERSION;

struct BrokerOptions {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 50007;         ///< 0: let the system choose (see port())
  std::string record_path;            ///< empty: no record
  double flush_interval = 1.0;        ///< [s] between record flushes
  SessionLimits limits;
  nlohmann::json default_source = {{"kind", "stokes5"}, {"H", 0.1}, {"T", 1.2}, {"ramp_periods", 2}};
  double default_fade_time = 2.0;     ///< [s]
  std::size_t max_sessions = 64;      ///< sessions (after hello); more get error "busy"
  std::size_t max_control = 8;        ///< control connections (control before any hello)
  std::size_t max_pending = 16;       ///< connections that have sent nothing yet
  std::vector<std::string> data_dirs;  ///< where clients' replay files are read (none: refused)
  std::string output_dir;              ///< where clients' record files are written (empty: refused)
  double max_catch_up = 600.0;        ///< [s] of simulated time a source may step in one request
  std::size_t max_model_nodes = 50000;  ///< nodes of a client's FNPF grid (its steps hold the I/O thread)
  std::string control_secret;         ///< required "auth" of privileged controls (empty: none pass)
  std::uint64_t record_max_bytes = std::uint64_t{64} << 30;          ///< whole record [bytes]
  std::uint64_t session_record_max_bytes = std::uint64_t{16} << 30;  ///< one session's rows
  std::string resume_path;            ///< a killed broker's record whose sessions may be taken up
  bool handle_signals = true;         ///< SIGINT/SIGTERM shut the broker down
  double check_window = 0.0;          ///< [s] accuracy-check window; 0: the source's period
  double check_h_over_dp = 2.0;       ///< checks compare errors with h = this x dp
};

class Broker {
 public:
  /// Binds and listens at once (throws InputError if the address is unusable).
  Broker(boost::asio::io_context& io, BrokerOptions options);
  ~Broker();

  void start();
  void shutdown(const char* why);
  std::uint16_t port() const { return port_; }
  std::size_t live_sessions() const { return sessions_.size(); }

 private:
  void accept();
  ControlJob control(const nlohmann::json& body);
  bool claim(std::uint64_t id, Slot kind);
  std::size_t count(Slot kind) const;
  void refuse(boost::asio::ip::tcp::socket socket);
  void arm_flush();
  void flush_record();

  boost::asio::io_context& io_;
  BrokerOptions options_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::signal_set signals_;
  boost::asio::steady_timer flush_timer_;
  boost::asio::steady_timer accept_retry_;
  boost::asio::thread_pool workers_{1};  ///< source building and catch-up, off the I/O thread
  std::unique_ptr<Recorder> recorder_;
  struct Connection {
    std::weak_ptr<Session> session;
    Slot slot = Slot::pending;
  };
  std::map<std::uint64_t, Connection> sessions_;
  std::map<std::uint64_t, ResumableSession> resumable_;  ///< from --resume, by session id
  std::set<std::uint64_t> taken_;                        ///< of those, the ones taken up
  std::uint64_t next_id_ = 1;
  std::uint16_t port_ = 0;
  bool stopping_ = false;
};

}  // namespace wavebroker::server
