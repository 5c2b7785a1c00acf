#include "server/broker.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>

#include "common/input_error.hpp"
#include "common/log.hpp"
#include "protocol/codec.hpp"

namespace wavebroker::server {

namespace asio = boost::asio;
using boost::system::error_code;
using tcp = asio::ip::tcp;

namespace {

tcp::endpoint endpoint_of(const BrokerOptions& o) {
  error_code ec;
  const auto address = asio::ip::make_address(o.bind, ec);
  if (ec) throw InputError("--bind: \"" + o.bind + "\" is not an IP address (" + ec.message() + ")");
  return {address, o.port};
}

}  // namespace

Broker::Broker(asio::io_context& io, BrokerOptions options)
    : io_(io),
      options_(std::move(options)),
      acceptor_(io),
      signals_(io),
      flush_timer_(io),
      accept_retry_(io) {
  const tcp::endpoint ep = endpoint_of(options_);
  error_code ec;
  acceptor_.open(ep.protocol(), ec);
  if (!ec) acceptor_.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) acceptor_.bind(ep, ec);
  if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw InputError("cannot listen on " + options_.bind + ":" + std::to_string(options_.port) +
                     ": " + ec.message() +
                     (ec == asio::error::address_in_use ? " (another broker running? try --port)" : ""));
  }
  port_ = acceptor_.local_endpoint().port();
  if (!options_.resume_path.empty()) {
    std::error_code same_ec;
    if (options_.resume_path == options_.record_path ||
        std::filesystem::equivalent(options_.resume_path, options_.record_path, same_ec)) {
      throw InputError("--resume " + options_.resume_path + ": give the new record another name (--record): "
                       "the old one is read while the new one is written");
    }
    resumable_ = read_resumable(options_.resume_path);  // before a new record could replace it
    for (const auto& [id, s] : resumable_) next_id_ = std::max(next_id_, id + 1);
  }
  if (!options_.record_path.empty()) {
    recorder_ = std::make_unique<Recorder>(options_.record_path, options_.record_max_bytes,
                                           options_.session_record_max_bytes);
  }
}

Broker::~Broker() {
  // The worker first: nothing may still work on a session's request while the sessions end.
  workers_.stop();
  workers_.join();
  // Sessions still alive (io_context stopped early) end their records while the recorder exists;
  // otherwise handlers destroyed later with the io_context would reach a freed recorder.
  std::vector<std::shared_ptr<Session>> open;
  for (auto& [id, c] : sessions_) {
    if (auto s = c.session.lock()) open.push_back(std::move(s));
  }
  for (auto& s : open) s->abort("broker destroyed");
  try {
    recorder_.reset();  // flushes and closes the file
  } catch (...) {
  }
}

void Broker::start() {
  logger("broker")->info("listening on {}:{}{}", options_.bind, port_,
                         recorder_ ? ", recording to " + recorder_->path() : ", not recording");
  if (!options_.resume_path.empty()) {
    std::size_t open = 0;
    for (const auto& [id, s] : resumable_) open += s.ended ? 0 : 1;
    logger("broker")->info("--resume {}: {} session(s) its clients may take up", options_.resume_path, open);
  }
  if (options_.handle_signals) {
    signals_.add(SIGINT);
    signals_.add(SIGTERM);
    signals_.async_wait([this](const error_code& ec, int signo) {
      if (ec) return;
      shutdown(signo == SIGINT ? "SIGINT" : "SIGTERM");
    });
  }
  if (recorder_) arm_flush();
  accept();
}

void Broker::accept() {
  acceptor_.async_accept([this](const error_code& ec, tcp::socket socket) {
    if (stopping_ || ec == asio::error::operation_aborted) return;
    if (ec) {
      // Out of file descriptors and the like: retry in 100 ms instead of spinning on the error.
      logger("broker")->warn("accept failed: {} (retrying in 100 ms)", ec.message());
      accept_retry_.expires_after(std::chrono::milliseconds(100));
      accept_retry_.async_wait([this](const error_code& wec) {
        if (!wec && !stopping_) accept();
      });
      return;
    }
    if (count(Slot::pending) >= options_.max_pending) {
      refuse(std::move(socket));
      accept();
      return;
    }
    const std::uint64_t id = next_id_++;
    error_code pec;
    const auto peer = socket.remote_endpoint(pec);
    logger("broker")->info("session {}: connection from {}", id,
                           pec ? std::string("?") : peer.address().to_string() + ":" + std::to_string(peer.port()));
    SessionConfig cfg;
    cfg.broker_name = kBrokerName;
    cfg.default_source = options_.default_source;
    cfg.default_fade_time = options_.default_fade_time;
    cfg.check_window = options_.check_window;
    cfg.check_h_over_dp = options_.check_h_over_dp;
    cfg.recorder = recorder_.get();
    cfg.live_sessions = [this] { return sessions_.size(); };
    cfg.broker_control = [this](const nlohmann::json& body) { return control(body); };
    cfg.claim_slot = [this, id](Slot kind) { return claim(id, kind); };
    cfg.control_secret = options_.control_secret;
    cfg.policy.files = {false, options_.data_dirs, options_.output_dir};
    cfg.policy.max_catch_up = options_.max_catch_up;
    cfg.policy.max_model_nodes = options_.max_model_nodes;
    cfg.defer_work = true;
    cfg.find_resumable = [this](std::uint64_t old) -> const ResumableSession* {
      const auto it = resumable_.find(old);
      return it == resumable_.end() || taken_.count(old) ? nullptr : &it->second;
    };
    cfg.take_resumable = [this](std::uint64_t old) { return taken_.insert(old).second; };
    auto session = std::make_shared<Session>(
        std::move(socket), std::make_unique<SessionLogic>(id, std::move(cfg)), options_.limits,
        [this](std::uint64_t closed_id) {
          sessions_.erase(closed_id);
          if (stopping_ && sessions_.empty()) flush_timer_.cancel();  // nothing left to wait for
          logger("broker")->info("session {}: closed ({} still open)", closed_id, sessions_.size());
        },
        [this] { shutdown("a client's shutdown command"); }, workers_.get_executor());
    sessions_[id] = {session, Slot::pending};
    session->start();
    accept();
  });
}

std::size_t Broker::count(Slot kind) const {
  std::size_t n = 0;
  for (const auto& [id, c] : sessions_) n += c.slot == kind ? 1 : 0;
  return n;
}

bool Broker::claim(std::uint64_t id, Slot kind) {
  const auto it = sessions_.find(id);
  if (it == sessions_.end()) return false;
  const std::size_t limit = kind == Slot::session ? options_.max_sessions
                            : kind == Slot::control ? options_.max_control
                                                    : options_.max_pending;
  if (count(kind) >= limit) {
    logger("broker")->warn("session {}: refused: all {} {} slots are taken (--max-{})", id, limit,
                           kind == Slot::session ? "session" : "control",
                           kind == Slot::session ? "sessions" : "control");
    return false;
  }
  it->second.slot = kind;
  return true;
}

// Authorized by the sender's SessionLogic (PROTOCOL.md §8.1) before it gets here.
ControlJob Broker::control(const nlohmann::json& body) {
  const std::string command = body.value("command", "");
  if (body.contains("session")) {  // an unsigned integer: the decoder checked it
    const std::uint64_t target = body["session"].get<std::uint64_t>();
    const auto it = sessions_.find(target);
    auto session = it == sessions_.end() ? nullptr : it->second.session.lock();
    if (!session) {
      return {{{"command", command}, {"ok", false},
               {"error", "no open session " + std::to_string(target) + " (see status for the open ones)"}}, {}};
    }
    ControlJob job = session->control(body);
    if (job.work) {  // the target may close while its new source is built
      job.work = [work = std::move(job.work), weak = std::weak_ptr<Session>(session), command,
                  target]() -> std::function<nlohmann::json()> {
        auto make_reply = work();
        return [make_reply, weak, command, target]() -> nlohmann::json {
          const auto s = weak.lock();
          if (s && !s->closed()) return make_reply();
          return {{"command", command}, {"ok", false},
                  {"error", "session " + std::to_string(target) + " closed meanwhile"}};
        };
      };
    }
    return job;
  }
  // Broker-wide status: the open sessions, one line each, the first kMaxSessionsListed by id.
  nlohmann::json list = nlohmann::json::array();
  for (const auto& [id, c] : sessions_) {
    if (list.size() == protocol::kMaxSessionsListed) break;
    if (auto s = c.session.lock()) list.push_back(s->summary());
  }
  return {{{"command", command}, {"ok", true},          {"broker", kBrokerName}, {"port", port_},
           {"open_sessions", sessions_.size()}, {"sessions", list}}, {}};
}

void Broker::refuse(tcp::socket socket) {
  logger("broker")->warn("refusing a connection: {} connections have not yet said what they are "
                         "(--max-pending)", count(Slot::pending));
  const protocol::Bytes f = protocol::frame(protocol::ErrorMessage{
      protocol::ErrorCode::busy, "the broker already holds " + std::to_string(count(Slot::pending)) +
                                     " new connections that have sent nothing yet (its --max-pending); "
                                     "try again later"});
  error_code ignored;
  asio::write(socket, asio::buffer(f), ignored);  // ~100 bytes to a fresh socket: never blocks
  socket.shutdown(tcp::socket::shutdown_both, ignored);
}

void Broker::arm_flush() {
  flush_timer_.expires_after(std::chrono::duration_cast<asio::steady_timer::duration>(
      std::chrono::duration<double>(options_.flush_interval)));
  flush_timer_.async_wait([this](const error_code& ec) {
    if (ec || stopping_) return;
    flush_record();
    arm_flush();
  });
}

void Broker::flush_record() {
  if (!recorder_) return;
  try {
    recorder_->flush();
  } catch (const std::exception& e) {
    logger("record")->error("flushing {} failed: {}", recorder_->path(), e.what());
  }
}

void Broker::shutdown(const char* why) {
  if (stopping_) return;
  stopping_ = true;
  logger("broker")->info("shutting down ({}): closing {} session(s)", why, sessions_.size());
  error_code ignored;
  acceptor_.close(ignored);
  signals_.cancel(ignored);
  accept_retry_.cancel();
  flush_timer_.cancel();
  // Copy first: a session's close callback erases it from sessions_.
  std::vector<std::shared_ptr<Session>> open;
  for (auto& [id, c] : sessions_) {
    if (auto s = c.session.lock()) open.push_back(std::move(s));
  }
  for (auto& s : open) s->shutdown();
  flush_record();
  if (sessions_.empty()) return;
  logger("broker")->info("record flushed; broker stops when the last bye is written");
  // A client that stops reading must not keep the broker alive: give the byes 2 s.
  flush_timer_.expires_after(std::chrono::seconds(2));
  flush_timer_.async_wait([this](const error_code& ec) {
    if (ec) return;
    logger("broker")->warn("some clients did not take their bye within 2 s; stopping anyway");
    io_.stop();
  });
}

}  // namespace wavebroker::server
