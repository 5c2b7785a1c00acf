#pragma once
// Encoding and decoding of every message's payload (frame.hpp does the header). Pure
// functions over byte buffers. Decoders check types, keys and lengths and throw ProtocolError
// naming the field (e.g. "hello.scene.inlet.z[3]"); they do not judge the physics or the ranges:
// that is rules.hpp's job.

#include <cstdint>
#include <span>
#include <vector>

#include "protocol/frame.hpp"
#include "protocol/messages.hpp"
#include "protocol/rules.hpp"

namespace wavebroker::protocol {

using Bytes = std::vector<std::uint8_t>;
using ByteSpan = std::span<const std::uint8_t>;

/// Largest JSON array (levels, gauges, two-way samples) a message may carry.
inline constexpr std::size_t kMaxArray = 65536;

Bytes encode(const Hello& m);
Bytes encode(const Welcome& m);
Bytes encode(const StepRequest& m);
Bytes encode(const StepReply& m);
Bytes encode(const Control& m);
Bytes encode(const ControlReply& m);
Bytes encode(const ErrorMessage& m);  ///< the message is cut to kMaxErrorMessage bytes
Bytes encode(const Bye& m);

/// A hello of another protocol_version throws ProtocolError(unsupported_version) before any
/// other key is read.
Hello decode_hello(ByteSpan payload);
Welcome decode_welcome(ByteSpan payload);
StepRequest decode_step_request(ByteSpan payload);
StepReply decode_step_reply(ByteSpan payload);
/// Checks the command, the keys each command takes and their types (PROTOCOL.md §5.3).
Control decode_control(ByteSpan payload);
ControlReply decode_control_reply(ByteSpan payload);
ErrorMessage decode_error(ByteSpan payload);
Bye decode_bye(ByteSpan payload);

/// Message type of each message struct, for framing.
constexpr MessageType type_of(const Hello&) { return MessageType::hello; }
constexpr MessageType type_of(const Welcome&) { return MessageType::welcome; }
constexpr MessageType type_of(const StepRequest&) { return MessageType::step_request; }
constexpr MessageType type_of(const StepReply&) { return MessageType::step_reply; }
constexpr MessageType type_of(const Control&) { return MessageType::control; }
constexpr MessageType type_of(const ControlReply&) { return MessageType::control_reply; }
constexpr MessageType type_of(const ErrorMessage&) { return MessageType::error; }
constexpr MessageType type_of(const Bye&) { return MessageType::bye; }

/// A whole frame (header + payload) for a message.
template <class Message>
Bytes frame(const Message& m) {
  return encode_frame(type_of(m), encode(m));
}

/// Exact payload sizes of the binary step messages [bytes].
std::size_t step_request_size(std::size_t n_gauge, std::size_t n_two_way);
std::size_t step_reply_size(std::size_t n_in, std::size_t n_out, std::size_t n_gauge);

}  // namespace wavebroker::protocol
