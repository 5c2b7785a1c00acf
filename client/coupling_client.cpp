#include "client/coupling_client.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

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
                        last_error + " (is wavebroker running?)");
  }
  scene_ = scene;
  protocol::Hello hello{protocol::kProtocolVersion, options_.client_name, scene, source};
  send(protocol::frame(hello));
  const Received r = receive();
  if (r.header.type != MessageType::welcome) unexpected(r, "welcome");
  welcome_ = decoded([&] { return protocol::decode_welcome(r.payload); });
  step_ = 0;
  t_ = scene.t_start;
  t_carry_ = 0.0;
  return welcome_;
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
  send(protocol::frame(req));
  const Received r = receive();
  if (r.header.type != MessageType::step_reply) unexpected(r, "step_reply");
  reply_ = decoded([&] { return protocol::decode_step_reply(r.payload); });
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
      throw CouplingError("sending to the broker failed: " + why);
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
        throw CouplingError(std::string("the broker closed the connection while we waited for ") + what);
      }
      if (n < 0) {
        const bool timeout = errno == EAGAIN || errno == EWOULDBLOCK;
        const std::string why = errno_text();
        close_socket();
        throw CouplingError(timeout ? "no answer from the broker within " +
                                          number_text(options_.timeout) + " s"
                                    : "receiving from the broker failed: " + why);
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
