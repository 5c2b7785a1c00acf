// The binary step messages (PROTOCOL.md §6): little-endian counts and float64 arrays whose
// lengths are checked against the counts before anything is read.
#include <string>

#include "protocol/byte_buffer.hpp"
#include "protocol/codec.hpp"

namespace wavebroker::protocol {
namespace {

std::uint32_t count(std::size_t n, const char* what) {
  if (n > kMaxArray) {
    throw ProtocolError(ErrorCode::wrong_length, std::string(what) + ": " + std::to_string(n) +
                                                     " values, at most " +
                                                     std::to_string(kMaxArray) + " allowed");
  }
  return static_cast<std::uint32_t>(n);
}

std::uint32_t read_count(ByteReader& r, const char* what) {
  const std::uint32_t n = r.u32();
  if (n > kMaxArray) {
    throw ProtocolError(ErrorCode::wrong_length, std::string(what) + ": count " +
                                                     std::to_string(n) + " above the limit " +
                                                     std::to_string(kMaxArray));
  }
  return n;
}

void check_size(ByteSpan payload, std::size_t expected, const char* what) {
  if (payload.size() != expected) {
    throw ProtocolError(ErrorCode::wrong_length, std::string(what) + ": " +
                                                     std::to_string(payload.size()) +
                                                     " bytes, its counts need " +
                                                     std::to_string(expected));
  }
}

}  // namespace

std::size_t step_request_size(std::size_t n_gauge, std::size_t n_two_way) {
  return 32 + 8 * (n_gauge + n_two_way);
}

std::size_t step_reply_size(std::size_t n_in, std::size_t n_out, std::size_t n_gauge) {
  return 40 + 8 * (n_in + n_out + n_gauge);
}

Bytes encode(const StepRequest& m) {
  Bytes out;
  out.reserve(step_request_size(m.eta_gauge.size(), m.eta_two_way.size()));
  ByteWriter w(out);
  w.u64(m.step);
  w.f64(m.t);
  w.f64(m.dt);
  w.u32(count(m.eta_gauge.size(), "step_request.eta_gauge"));
  w.u32(count(m.eta_two_way.size(), "step_request.eta_two_way"));
  w.f64s(m.eta_gauge);
  w.f64s(m.eta_two_way);
  return out;
}

StepRequest decode_step_request(ByteSpan payload) {
  ByteReader r(payload, "step_request");
  StepRequest m;
  m.step = r.u64();
  m.t = r.f64();
  m.dt = r.f64();
  const std::uint32_t n_gauge = read_count(r, "step_request.n_gauge");
  const std::uint32_t n_two_way = read_count(r, "step_request.n_two_way");
  check_size(payload, step_request_size(n_gauge, n_two_way), "step_request");
  m.eta_gauge = r.f64s(n_gauge);
  m.eta_two_way = r.f64s(n_two_way);
  return m;
}

Bytes encode(const StepReply& m) {
  const BoundaryValues& v = m.values;
  Bytes out;
  out.reserve(step_reply_size(v.u_in.size(), v.u_out.size(), v.eta_target.size()));
  ByteWriter w(out);
  w.u64(m.step);
  w.f64(v.t);
  w.u32(m.flags);
  w.u32(count(v.u_in.size(), "step_reply.u_in"));
  w.u32(count(v.u_out.size(), "step_reply.u_out"));
  w.u32(count(v.eta_target.size(), "step_reply.eta_target"));
  w.f64(v.eta_in);
  w.f64s(v.u_in);
  w.f64s(v.u_out);
  w.f64s(v.eta_target);
  return out;
}

StepReply decode_step_reply(ByteSpan payload) {
  ByteReader r(payload, "step_reply");
  StepReply m;
  m.step = r.u64();
  m.values.t = r.f64();
  m.flags = r.u32();
  const std::uint32_t n_in = read_count(r, "step_reply.n_in");
  const std::uint32_t n_out = read_count(r, "step_reply.n_out");
  const std::uint32_t n_gauge = read_count(r, "step_reply.n_gauge");
  check_size(payload, step_reply_size(n_in, n_out, n_gauge), "step_reply");
  m.values.eta_in = r.f64();
  m.values.u_in = r.f64s(n_in);
  m.values.u_out = r.f64s(n_out);
  m.values.eta_target = r.f64s(n_gauge);
  return m;
}

}  // namespace wavebroker::protocol
