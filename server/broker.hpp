#pragma once
// The listener: accepts TCP connections, gives each its own Session (own state, own source),
// flushes the HDF5 record periodically, and shuts everything down on SIGINT/SIGTERM or on a
// client's shutdown command: stop accepting, send bye to every session, flush and close the
// record, let io_context::run() return.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <utility>  // before Asio: Boost 1.74 Asio uses std::exchange without including it

#include <boost/asio.hpp>
#include <nlohmann/json.hpp>

#include "server/recorder.hpp"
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
  std::size_t max_sessions = 64;      ///< further connections get error "busy" and are closed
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
  nlohmann::json control(const nlohmann::json& body);
  void refuse(boost::asio::ip::tcp::socket socket);
  void arm_flush();
  void flush_record();

  boost::asio::io_context& io_;
  BrokerOptions options_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::signal_set signals_;
  boost::asio::steady_timer flush_timer_;
  boost::asio::steady_timer accept_retry_;
  std::unique_ptr<Recorder> recorder_;
  std::map<std::uint64_t, std::weak_ptr<Session>> sessions_;
  std::uint64_t next_id_ = 1;
  std::uint16_t port_ = 0;
  bool stopping_ = false;
};

}  // namespace wavebroker::server
