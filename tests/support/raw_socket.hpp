#pragma once
// A bare TCP connection for tests that must send bytes no well-behaved client would.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <optional>
#include <stdexcept>

#include "protocol/codec.hpp"

namespace wavebroker::testing_support {

class RawSocket {
 public:
  explicit RawSocket(std::uint16_t port, double timeout = 5.0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    timeval tv{static_cast<time_t>(timeout), 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      throw std::runtime_error("RawSocket: connect failed");
    }
  }
  ~RawSocket() { close(); }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  /// Ends the sending half only (shutdown(SHUT_WR)): the broker reads end-of-stream and can still
  /// write back.
  void shutdown_write() { ::shutdown(fd_, SHUT_WR); }
  void send(const protocol::Bytes& b) {
    ASSERT_EQ(::send(fd_, b.data(), b.size(), MSG_NOSIGNAL), static_cast<ssize_t>(b.size()));
  }
  /// Next complete frame, or nullopt if the broker closed the connection (or timeout).
  std::optional<std::pair<protocol::FrameHeader, protocol::Bytes>> receive() {
    std::uint8_t chunk[4096];
    while (true) {
      if (auto f = protocol::next_frame(buf_)) {
        auto frame = std::make_pair(f->header, protocol::Bytes(f->payload.begin(), f->payload.end()));
        buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(f->consumed));
        return frame;
      }
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0) return std::nullopt;
      buf_.insert(buf_.end(), chunk, chunk + n);
    }
  }
  /// True if the broker closed its side (recv returns 0) within the receive timeout.
  bool closed_by_peer() {
    std::uint8_t b;
    return ::recv(fd_, &b, 1, 0) == 0;
  }

 private:
  int fd_ = -1;
  protocol::Bytes buf_;  ///< bytes received but not yet returned as frames
};

}  // namespace wavebroker::testing_support
