#include "server/session.hpp"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <chrono>

#include "common/log.hpp"

namespace wavebroker::server {

namespace asio = boost::asio;
using boost::system::error_code;

Session::Session(asio::ip::tcp::socket socket, std::unique_ptr<SessionLogic> logic,
                 SessionLimits limits, Closed on_closed, ShutdownRequest on_shutdown,
                 asio::any_io_executor worker)
    : socket_(std::move(socket)),
      timer_(socket_.get_executor()),
      logic_(std::move(logic)),
      limits_(limits),
      on_closed_(std::move(on_closed)),
      on_shutdown_(std::move(on_shutdown)),
      worker_(std::move(worker)) {}

void Session::start() {
  error_code ec;
  socket_.set_option(asio::ip::tcp::no_delay(true), ec);
  if (ec) logger("session")->warn("session {}: TCP_NODELAY not set: {}", id(), ec.message());
  // A client whose host vanished is noticed within 10 + 3 x 5 s, whatever the idle timeout.
  socket_.set_option(asio::socket_base::keep_alive(true), ec);
  const int idle = 10, interval = 5, count = 3;
  ::setsockopt(socket_.native_handle(), IPPROTO_TCP, TCP_KEEPIDLE, &idle, sizeof idle);
  ::setsockopt(socket_.native_handle(), IPPROTO_TCP, TCP_KEEPINTVL, &interval, sizeof interval);
  ::setsockopt(socket_.native_handle(), IPPROTO_TCP, TCP_KEEPCNT, &count, sizeof count);
  connected_ = last_frame_ = std::chrono::steady_clock::now();
  arm_timer(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(limit())));
  read_header();
}

double Session::limit() const {
  return logic_->ready() ? limits_.idle_timeout : limits_.hello_timeout;
}

void Session::arm_timer(std::chrono::steady_clock::duration after) {
  timer_.expires_after(after);
  timer_.async_wait([self = shared_from_this()](const error_code& ec) {
    if (ec || self->closed_ || self->close_after_write_) return;  // cancelled or closing
    self->on_timer();
  });
}

void Session::on_timer() {
  const auto allowed = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(limit()));
  // The hello deadline counts from the connection, whatever else came meanwhile (a control
  // connection's status requests too); once ready, from the last frame.
  const auto deadline = (logic_->ready() ? last_frame_ : connected_) + allowed;
  const auto now = std::chrono::steady_clock::now();
  if (working_) {  // the broker is working on this session's request: not the client's delay
    last_frame_ = now;
    arm_timer(allowed);
    return;
  }
  if (now < deadline) {
    arm_timer(deadline - now);  // a frame came in meanwhile: wait for the rest
    return;
  }
  if (!write_queue_.empty()) {  // it does not even take its replies: no point in an error frame
    logger("session")->warn("session {}: client took no data for {} s; closing it", id(), limit());
    close("client stopped reading");
    return;
  }
  apply(logic_->on_timeout(limit()));
}

void Session::read_header() {
  asio::async_read(socket_, asio::buffer(header_bytes_),
                   [self = shared_from_this()](const error_code& ec, std::size_t n) {
                     self->on_header(ec, n);
                   });
}

void Session::on_header(const error_code& ec, std::size_t n) {
  if (closed_) return;
  if (ec) {
    if (ec == asio::error::eof && n == 0) {
      logger("session")->warn("session {}: client disconnected without bye (at step {})", id(),
                              logic_->next_step());
    } else if (ec == asio::error::eof) {
      truncated("frame header: the stream ended after " + std::to_string(n) + " of " +
                std::to_string(protocol::kHeaderSize) + " bytes");
      return;
    } else if (ec != asio::error::operation_aborted) {
      logger("session")->warn("session {}: read failed: {}", id(), ec.message());
    }
    close("connection lost");
    return;
  }
  try {
    header_ = protocol::decode_header(header_bytes_, limits_.max_payload);
  } catch (const protocol::ProtocolError& e) {
    apply(logic_->on_protocol_error(e));
    return;
  }
  try {
    payload_.resize(header_.length);  // length already checked against max_payload
  } catch (const std::bad_alloc&) {
    apply(logic_->on_protocol_error(protocol::ProtocolError(
        protocol::ErrorCode::internal, "out of memory for a " + std::to_string(header_.length) +
                                           "-byte payload; try again later")));
    return;
  }
  asio::async_read(socket_, asio::buffer(payload_),
                   [self = shared_from_this()](const error_code& ec, std::size_t n) {
                     self->on_payload(ec, n);
                   });
}

void Session::on_payload(const error_code& ec, std::size_t n) {
  if (closed_) return;
  if (ec == asio::error::eof) {
    truncated(std::string(protocol::message_name(header_.type)) + ": the stream ended after " +
              std::to_string(n) + " of the " + std::to_string(header_.length) + " payload bytes");
    return;
  }
  if (ec) {
    logger("session")->warn("session {}: reading a {} payload failed ({} of {} bytes): {}", id(),
                            protocol::message_name(header_.type), n, header_.length, ec.message());
    close("read failed");
    return;
  }
  Outcome outcome;
  try {
    protocol::verify_payload(header_, payload_);
    outcome = logic_->on_frame(header_, payload_);
  } catch (const protocol::ProtocolError& e) {
    outcome = logic_->on_protocol_error(e);
  }
  last_frame_ = std::chrono::steady_clock::now();
  apply(std::move(outcome));
  read_on();
}

// Back-pressure: a client that sends without reading its replies is not read further until
// they are written, so queued replies stay bounded (at most one outcome's frames); nor while
// its request is being worked on.
void Session::read_on() {
  if (closed_ || close_after_write_ || working_) return;
  if (write_queue_.empty()) {
    read_header();
  } else {
    read_paused_ = true;
  }
}

void Session::start_work(Work work) {
  working_ = true;
  asio::post(worker_, [self = shared_from_this(), work = std::move(work)] {
    Finish finish;
    try {
      finish = work();
    } catch (const std::exception& e) {  // Work catches its own errors; this is the last guard
      const std::string text = e.what();
      finish = [text]() -> Outcome { throw std::runtime_error(text); };
    }
    asio::post(self->socket_.get_executor(), [self, finish = std::move(finish)] {
      self->working_ = false;
      if (self->closed_) {
        self->logic_->finish(self->finish_after_work_);
        return;
      }
      self->apply(self->logic_->complete(finish));
      self->read_on();
    });
  });
}

void Session::apply(Outcome outcome) {
  for (auto& f : outcome.frames) send(std::move(f));
  if (outcome.work) {
    start_work(std::move(outcome.work));
    return;
  }
  if (outcome.after == After::keep_open) return;
  close_after_write_ = true;
  timer_.cancel();
  if (write_queue_.empty()) close("done");
  if (outcome.after == After::shutdown_broker && on_shutdown_) {
    asio::post(socket_.get_executor(), on_shutdown_);
  }
}

void Session::send(protocol::Bytes frame) {
  write_queue_.push_back(std::move(frame));
  if (write_queue_.size() == 1) write_next();
}

void Session::write_next() {
  asio::async_write(socket_, asio::buffer(write_queue_.front()),
                    [self = shared_from_this()](const error_code& ec, std::size_t) {
                      if (self->closed_) return;
                      if (ec) {
                        logger("session")->warn("session {}: write failed: {}", self->id(),
                                                ec.message());
                        self->close("write failed");
                        return;
                      }
                      self->write_queue_.pop_front();
                      if (!self->write_queue_.empty()) {
                        self->write_next();
                      } else if (self->close_after_write_) {
                        self->close("done");
                      } else if (self->read_paused_) {
                        self->read_paused_ = false;
                        self->read_header();
                      }
                    });
}

// The peer ended its stream inside a frame (PROTOCOL.md §3): an error frame goes out on the half
// that is still open, then the connection closes. A peer that closed both halves does not see it.
void Session::truncated(const std::string& what) {
  apply(logic_->on_protocol_error(protocol::ProtocolError(protocol::ErrorCode::truncated, what)));
}

void Session::shutdown() {
  if (closed_) return;
  if (working_) {  // its request still runs on the worker: no bye to send yet
    close("broker shutdown");
    return;
  }
  apply(logic_->on_shutdown());
}

void Session::close(const char* why) {
  if (closed_) return;
  closed_ = true;
  if (working_) {
    finish_after_work_ = why;  // the worker still reads this session's request: finish after it
    logic_->close_record(why);
  } else {
    logic_->finish(why);
  }
  timer_.cancel();
  error_code ignored;
  socket_.shutdown(asio::ip::tcp::socket::shutdown_both, ignored);
  socket_.close(ignored);
  if (on_closed_) on_closed_(id());
}

}  // namespace wavebroker::server
