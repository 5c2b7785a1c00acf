#pragma once
// Framing: every message on the wire is a 16-byte header followed by its payload.
//
//   offset  size  field
//        0     4  magic "WVBK" (0x57 0x56 0x42 0x4B)
//        4     2  protocol version, u16 little-endian (kProtocolVersion)
//        6     2  message type, u16 little-endian (MessageType)
//        8     4  payload length in bytes, u32 little-endian (<= the receiver's limit)
//       12     4  CRC-32 of the payload, u32 little-endian (see crc32.hpp)
//
// The header is validated (magic, version, type, length against the limit) before any payload
// buffer is allocated. Pure functions: no sockets here, so the decoder can be fuzzed.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace wavebroker::protocol {

inline constexpr std::array<std::uint8_t, 4> kMagic{0x57, 0x56, 0x42, 0x4B};  // "WVBK"
inline constexpr std::uint16_t kProtocolVersion = 2;
inline constexpr std::size_t kHeaderSize = 16;
/// Default largest payload a receiver accepts: 1 MiB, about 130,000 float64 values.
inline constexpr std::uint32_t kDefaultMaxPayload = 1u << 20;

enum class MessageType : std::uint16_t {
  hello = 1,          ///< client -> broker, JSON
  welcome = 2,        ///< broker -> client, JSON
  step_request = 3,   ///< client -> broker, binary
  step_reply = 4,     ///< broker -> client, binary
  control = 5,        ///< client -> broker, JSON
  control_reply = 6,  ///< broker -> client, JSON
  error = 7,          ///< either way, JSON; the sender closes the session after it
  bye = 8,            ///< either way, JSON; orderly end of the session
};

/// Name of a message type ("step_request"), "unknown" for values outside the enum.
const char* message_name(MessageType type);

struct FrameHeader {
  std::uint16_t version = kProtocolVersion;
  MessageType type = MessageType::hello;
  std::uint32_t length = 0;  ///< payload bytes
  std::uint32_t crc = 0;     ///< CRC-32 of the payload
};

/// Header bytes for `payload` of message `type`.
std::array<std::uint8_t, kHeaderSize> encode_header(MessageType type,
                                                    std::span<const std::uint8_t> payload);

/// Header followed by payload, in one contiguous buffer.
std::vector<std::uint8_t> encode_frame(MessageType type, std::span<const std::uint8_t> payload);

/// Validates the first kHeaderSize bytes of `bytes` and returns the header.
/// Throws ProtocolError: truncated (fewer than 16 bytes), bad_magic, unsupported_version,
/// unknown_type, oversize (length > max_payload). Never allocates.
FrameHeader decode_header(std::span<const std::uint8_t> bytes,
                          std::uint32_t max_payload = kDefaultMaxPayload);

/// Throws ProtocolError(bad_checksum) unless crc32(payload) == header.crc and
/// ProtocolError(wrong_length) unless payload.size() == header.length.
void verify_payload(const FrameHeader& header, std::span<const std::uint8_t> payload);

/// One complete frame found at the start of a byte stream.
struct FrameView {
  FrameHeader header;
  std::span<const std::uint8_t> payload;
  std::size_t consumed = 0;  ///< header + payload bytes
};

/// Splits the next frame off a stream buffer. Returns nullopt when more bytes are needed
/// (an incomplete header or payload); throws ProtocolError as decode_header/verify_payload do.
std::optional<FrameView> next_frame(std::span<const std::uint8_t> stream,
                                    std::uint32_t max_payload = kDefaultMaxPayload);

}  // namespace wavebroker::protocol
