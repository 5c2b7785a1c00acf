#include "client/coupling_client.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include "common/format.hpp"
#include "protocol/frame.hpp"

namespace wavebroker::client {
namespace {

using protocol::MessageType;

std::string errno_text() { return std::strerror(errno); }

// A reply that does not decode is the broker's fault, reported like any other coupling failure.
template <class Decode>
auto decoded(Decode&& decode) {
  try {
    return decode();
  } catch (const protocol::ProtocolError& e) {
    throw CouplingError(std::string("malformed reply from the broker: ") + e.what());
  }
}

timeval to_timeval(double seconds) {
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(seconds);
  tv.tv_usec = static_cast<suseconds_t>((seconds - static_cast<double>(tv.tv_sec)) * 1e6);
  return tv;
}

}  // namespace

CouplingClient::CouplingClient(ClientOptions options) : options_(std::move(options)) {
  if (!(options_.timeout > 0.0 && options_.timeout <= kMaxTimeout)) {
    throw CouplingError("timeout " + number_text(options_.timeout) + " s: expected (0, " +
                        number_text(kMaxTimeout) + "] s");
  }
}

CouplingClient::~CouplingClient() { close_socket(); }

void CouplingClient::close_socket() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

const protocol::Welcome& CouplingClient::connect(const protocol::Scene& scene,
                                                 const nlohmann::json& source) {
  if (fd_ >= 0) throw CouplingError("connect: already connected (one session per CouplingClient)");
  open_socket();
  scene_ = scene;
  source_ = source;
  protocol::Hello hello{protocol::kProtocolVersion, options_.client_name, scene, source};
  send(protocol::frame(hello));
  const Received r = receive();
  if (r.header.type != MessageType::welcome) unexpected(r, "welcome");
  welcome_ = decoded([&] { return protocol::decode_welcome(r.payload); });
  step_ = 0;
  t_ = scene.t_start;
  t_carry_ = 0.0;
  sent_.clear();
  return welcome_;
}

void CouplingClient::open_socket() {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(options_.port);
  if (const int rc = ::getaddrinfo(options_.host.c_str(), port.c_str(), &hints, &found); rc != 0) {
    throw CouplingError("cannot resolve broker host \"" + options_.host + "\": " + gai_strerror(rc));
  }
  std::string last_error = "no address";
  for (addrinfo* a = found; a && fd_ < 0; a = a->ai_next) {
    fd_ = ::socket(a->ai_family, a->ai_socktype, a->ai_protocol);
    if (fd_ < 0) continue;
    const timeval tv = to_timeval(options_.timeout);
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    ::setsockopt(fd_, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    const int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    // A broker whose host vanished is noticed within 10 + 3 x 5 s even between replies.
    const int idle = 10, interval = 5, count = 3;
    ::setsockopt(fd_, SOL_SOCKET, SO_KEEPALIVE, &one, sizeof one);
    ::setsockopt(fd_, IPPROTO_TCP, TCP_KEEPIDLE, &idle, sizeof idle);
    ::setsockopt(fd_, IPPROTO_TCP, TCP_KEEPINTVL, &interval, sizeof interval);
    ::setsockopt(fd_, IPPROTO_TCP, TCP_KEEPCNT, &count, sizeof count);
    if (::connect(fd_, a->ai_addr, a->ai_addrlen) != 0) {
      last_error = errno == EINPROGRESS || errno == EAGAIN
                       ? "no answer within " + number_text(options_.timeout) + " s"
                       : errno_text();
      close_socket();
    }
  }
  ::freeaddrinfo(found);
  if (fd_ < 0) {
    throw CouplingError("cannot connect to the broker at " + options_.host + ":" + port + ": " +
                        last_error + " (is wavebroker running?)", std::nullopt, true);
  }
}

const protocol::StepReply& CouplingClient::step(std::span<const double> eta_gauge,
                                                std::span<const double> eta_two_way, double dt) {
  if (fd_ < 0) throw CouplingError("step: not connected");
  protocol::StepRequest req;
  req.step = step_;
  req.t = t_;
  req.dt = dt > 0.0 ? dt : scene_.dt_coupling;
  req.eta_gauge.assign(eta_gauge.begin(), eta_gauge.end());
  req.eta_two_way.assign(eta_two_way.begin(), eta_two_way.end());
  for (int resumed = 0;; ++resumed) {
    try {
      exchange(req);
      break;
    } catch (const CouplingError& e) {
      if (!e.broker_lost() || !(options_.reconnect_for > 0.0) || resumed == 10) throw;
      resume(e.what());  // sends again what the broker's record lost; then this request again
    }
  }
  sent_.push_back(req);
  if (sent_.size() > options_.resume_window) sent_.pop_front();
  const auto& v = reply_.values;
  if (reply_.step != req.step) {
    throw CouplingError("step_reply for step " + std::to_string(reply_.step) + ", expected " +
                        std::to_string(req.step));
  }
  if (std::abs(v.t - (req.t + req.dt)) > 1e-9 * std::max(1.0, std::abs(v.t))) {
    throw CouplingError("step_reply " + std::to_string(reply_.step) + " holds for t = " +
                        number_text(v.t) + " s, expected t + dt = " +
                        number_text(req.t + req.dt) + " s");
  }
  if (v.u_in.size() != scene_.inlet.z.size() || v.u_out.size() != scene_.outlet.z.size() ||
      v.eta_target.size() != scene_.gauge_x.size()) {
    throw CouplingError("step_reply " + std::to_string(reply_.step) +
                        ": array lengths do not match the scene sent in hello");
  }
  ++step_;
  // Kahan-compensated t += dt: after 10^6 steps of 1e-3 s the plain sum is off by ~1e-10 s,
  // this by ~1e-16 s (the broker accepts 1e-9 relative, PROTOCOL.md §8).
  const double y = req.dt - t_carry_;
  const double sum = t_ + y;
  t_carry_ = (sum - t_) - y;
  t_ = sum;
  return reply_;
}

void CouplingClient::set_reconnect_for(double seconds) {
  if (!(seconds >= 0.0 && seconds <= kMaxTimeout)) {
    throw CouplingError("reconnect_for " + number_text(seconds) + " s: expected [0, " + number_text(kMaxTimeout) + "] s");
  }
  options_.reconnect_for = seconds;
}

void CouplingClient::exchange(const protocol::StepRequest& req) {
  send(protocol::frame(req));
  const Received r = receive();
  if (r.header.type != MessageType::step_reply) unexpected(r, "step_reply");
  reply_ = decoded([&] { return protocol::decode_step_reply(r.payload); });
}

void CouplingClient::resume(const std::string& why) {
  using Clock = std::chrono::steady_clock;
  const auto give_up = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(options_.reconnect_for));
  double wait = 0.2;
  for (int attempt = 1;; ++attempt) {
    close_socket();
    try {
      take_up();
      ++resumes_;
      if (options_.on_reconnect) {
        options_.on_reconnect("took session " + std::to_string(welcome_.session_id) + " up again at step " +
                              std::to_string(*welcome_.resume_from) + " after " + why);
      }
      return;
    } catch (const CouplingError& e) {
      if (!e.broker_lost()) {
        close_socket();
        throw CouplingError("the broker came back but did not take the session up (" + std::string(e.what()) +
                            "); it had been lost: " + why, e.code());
      }
      if (Clock::now() + std::chrono::duration<double>(wait) > give_up) {
        throw CouplingError("the broker was lost (" + why + ") and did not come back within " +
                            number_text(options_.reconnect_for) + " s; last try: " + e.what(), e.code(), true);
      }
      if (options_.on_reconnect) {
        options_.on_reconnect("broker lost (" + why + "); try " + std::to_string(attempt) + " failed (" +
                              e.what() + "), again in " + number_text(wait) + " s");
      }
      std::this_thread::sleep_for(std::chrono::duration<double>(wait));
      wait = std::min(2.0 * wait, 5.0);
    }
  }
}

// One try: hello with resume, then the requests from the broker's resume_from on, the last being
// the one the lost connection did not answer.
void CouplingClient::take_up() {
  open_socket();
  protocol::Hello hello{protocol::kProtocolVersion, options_.client_name, scene_, source_,
                        protocol::Resume{welcome_.session_id, welcome_.resume_token, step_}};
  send(protocol::frame(hello));
  // The broker serves the session's recorded steps again before it answers: allow it the time.
  const timeval longer = to_timeval(std::max(options_.timeout, options_.reconnect_for));
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &longer, sizeof longer);
  const Received r = receive();
  const timeval usual = to_timeval(options_.timeout);
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &usual, sizeof usual);
  if (r.header.type != MessageType::welcome) unexpected(r, "welcome");
  const protocol::Welcome w = decoded([&] { return protocol::decode_welcome(r.payload); });
  if (!w.resume_from || *w.resume_from > step_) {
    throw CouplingError("the broker's welcome to a resume says no step to go on from");
  }
  const std::uint64_t kept_from = step_ - sent_.size();
  if (*w.resume_from < kept_from) {
    throw CouplingError("the broker's record ends before step " + std::to_string(*w.resume_from) +
                        ", and this client keeps the requests from step " + std::to_string(kept_from) +
                        " only (raise resume_window)");
  }
  welcome_ = w;
  for (std::uint64_t k = *w.resume_from; k < step_; ++k) {
    const protocol::StepRequest& again = sent_[static_cast<std::size_t>(k - kept_from)];
    send(protocol::frame(again));
    const Received a = receive();
    if (a.header.type != MessageType::step_reply) unexpected(a, "step_reply");
  }
}

nlohmann::json CouplingClient::control(const nlohmann::json& body) {
  if (fd_ < 0) throw CouplingError("control: not connected");
  send(protocol::frame(protocol::Control{body}));
  const Received r = receive();
  if (r.header.type != MessageType::control_reply) unexpected(r, "control_reply");
  return decoded([&] { return protocol::decode_control_reply(r.payload); }).body;
}

void CouplingClient::bye(const std::string& reason) {
  if (fd_ < 0) return;
  send(protocol::frame(protocol::Bye{reason}));
  const Received r = receive();
  close_socket();
  if (r.header.type != MessageType::bye) unexpected(r, "bye");
}

void CouplingClient::send(const protocol::Bytes& frame) {
  std::size_t sent = 0;
  while (sent < frame.size()) {
    const ssize_t n = ::send(fd_, frame.data() + sent, frame.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const bool timeout = errno == EAGAIN || errno == EWOULDBLOCK;
      const std::string why = timeout ? "the broker took nothing for " +
                                            number_text(options_.timeout) + " s"
                                      : errno_text();
      close_socket();
      throw CouplingError("sending to the broker failed: " + why, std::nullopt, true);
    }
    sent += static_cast<std::size_t>(n);
  }
}

CouplingClient::Received CouplingClient::receive() {
  auto read_exact = [this](std::uint8_t* dst, std::size_t len, const char* what) {
    std::size_t got = 0;
    while (got < len) {
      const ssize_t n = ::recv(fd_, dst + got, len - got, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n == 0) {
        close_socket();
        throw CouplingError(std::string("the broker closed the connection while we waited for ") + what,
                            std::nullopt, true);
      }
      if (n < 0) {
        const bool timeout = errno == EAGAIN || errno == EWOULDBLOCK;
        const std::string why = errno_text();
        close_socket();
        throw CouplingError(timeout ? "no answer from the broker within " +
                                          number_text(options_.timeout) + " s"
                                    : "receiving from the broker failed: " + why,
                            std::nullopt, true);
      }
      got += static_cast<std::size_t>(n);
    }
  };
  Received r;
  std::array<std::uint8_t, protocol::kHeaderSize> header{};
  read_exact(header.data(), header.size(), "a frame header");
  try {
    r.header = protocol::decode_header(header, options_.max_payload);
    r.payload.resize(r.header.length);
    read_exact(r.payload.data(), r.payload.size(), "a frame payload");
    protocol::verify_payload(r.header, r.payload);
  } catch (const protocol::ProtocolError& e) {
    close_socket();
    throw CouplingError(std::string("malformed frame from the broker: ") + e.what());
  }
  return r;
}

void CouplingClient::unexpected(const Received& r, const char* waiting_for) {
  close_socket();
  if (r.header.type == MessageType::error) {
    const auto e = decoded([&] { return protocol::decode_error(r.payload); });
    throw CouplingError("broker error " + std::string(protocol::error_name(e.code)) + ": " +
                            e.message,
                        e.code);
  }
  if (r.header.type == MessageType::bye) {
    const auto b = decoded([&] { return protocol::decode_bye(r.payload); });
    throw CouplingError("the broker ended the session (" + b.reason + ") while we waited for " +
                        waiting_for);
  }
  throw CouplingError(std::string("expected ") + waiting_for + " from the broker, got " +
                      protocol::message_name(r.header.type));
}

}  // namespace wavebroker::client
