#pragma once
// Error codes carried by error frames, and the exception the codec throws on bad input.
// The numeric values are part of the wire format (PROTOCOL.md, "Error codes"): never renumber.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace wavebroker::protocol {

enum class ErrorCode : std::uint16_t {
  bad_magic = 1,            ///< header does not start with "WVBK"
  unsupported_version = 2,  ///< header or hello version not supported
  oversize = 3,             ///< declared payload length above the limit
  truncated = 4,            ///< stream ended inside a frame
  unknown_type = 5,         ///< message type not defined
  bad_checksum = 6,         ///< payload CRC-32 does not match the header
  bad_payload = 7,          ///< payload malformed (bad JSON, missing or mistyped key)
  wrong_length = 8,         ///< binary payload or array of the wrong length
  bad_state = 9,            ///< message not allowed now (step before hello, ...)
  step_out_of_order = 10,   ///< step number or time not the expected next one
  non_finite = 11,          ///< NaN or infinity in a value
  bad_scene = 12,           ///< hello's scene is physically impossible
  bad_source = 13,          ///< wave-source spec rejected
  timeout = 14,             ///< peer silent for longer than the session allows
  shutting_down = 15,       ///< broker is stopping
  internal = 16,            ///< broker-side failure (bug or I/O)
  busy = 17,                ///< the broker already serves its maximum number of sessions
  unauthorized = 18,        ///< a control that needs the broker's secret came without it
};

/// Stable lower-case name of a code ("bad_magic"); "unknown" for values not in the enum.
std::string_view error_name(ErrorCode code);

/// Thrown by decoders and validators; the message says what is wrong and where.
class ProtocolError : public std::runtime_error {
 public:
  ProtocolError(ErrorCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace wavebroker::protocol
