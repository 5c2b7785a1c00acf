#pragma once
// The JSON payloads' text rules (PROTOCOL.md §2), checked before a decoder reads a key: one JSON
// object (RFC 8259) in UTF-8, no byte-order mark, no key twice in one object, nested at most
// kMaxJsonDepth levels. Each failure is ProtocolError(bad_payload) naming the message and where.

#include <cstddef>
#include <cstdint>
#include <span>

#include <nlohmann/json.hpp>

namespace wavebroker::protocol {

/// Deepest nesting of objects/arrays accepted in a JSON payload (a hello needs 4).
inline constexpr std::size_t kMaxJsonDepth = 32;

/// The payload as a JSON object; `what` names the message in errors ("hello").
nlohmann::json parse_json_payload(std::span<const std::uint8_t> payload, const char* what);

/// Compact JSON text of `j`; invalid UTF-8 in strings (never from a decoded payload) is replaced.
std::vector<std::uint8_t> dump_json_payload(const nlohmann::json& j);

}  // namespace wavebroker::protocol
