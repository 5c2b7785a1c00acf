#include "protocol/protocol_error.hpp"

#include <string>

#include "protocol/byte_buffer.hpp"

namespace wavebroker::protocol {

std::string_view error_name(ErrorCode code) {
  switch (code) {
    case ErrorCode::bad_magic: return "bad_magic";
    case ErrorCode::unsupported_version: return "unsupported_version";
    case ErrorCode::oversize: return "oversize";
    case ErrorCode::truncated: return "truncated";
    case ErrorCode::unknown_type: return "unknown_type";
    case ErrorCode::bad_checksum: return "bad_checksum";
    case ErrorCode::bad_payload: return "bad_payload";
    case ErrorCode::wrong_length: return "wrong_length";
    case ErrorCode::bad_state: return "bad_state";
    case ErrorCode::step_out_of_order: return "step_out_of_order";
    case ErrorCode::non_finite: return "non_finite";
    case ErrorCode::bad_scene: return "bad_scene";
    case ErrorCode::bad_source: return "bad_source";
    case ErrorCode::timeout: return "timeout";
    case ErrorCode::shutting_down: return "shutting_down";
    case ErrorCode::internal: return "internal";
    case ErrorCode::busy: return "busy";
    case ErrorCode::unauthorized: return "unauthorized";
  }
  return "unknown";
}

void ByteReader::need(std::size_t n) const {
  if (n > in_.size() - pos_) {
    throw ProtocolError(ErrorCode::wrong_length,
                        std::string(what_) + ": payload ends at byte " + std::to_string(in_.size()) +
                            ", needed " + std::to_string(n) + " more bytes at offset " +
                            std::to_string(pos_));
  }
}

}  // namespace wavebroker::protocol
