#include "protocol/json_payload.hpp"

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "common/format.hpp"
#include "protocol/protocol_error.hpp"

namespace wavebroker::protocol {
namespace {

using nlohmann::json;

[[noreturn]] void bad(const char* what, const std::string& text) {
  throw ProtocolError(ErrorCode::bad_payload, std::string(what) + ": " + text);
}

// Deepest nesting of arrays/objects in JSON text (brackets inside strings do not count).
// Checked before parsing: nlohmann recurses per level, and copies of a 10^5-deep value overflow
// the stack.
std::size_t nesting_depth(std::span<const std::uint8_t> text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (std::uint8_t c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      deepest = std::max(deepest, ++depth);
    } else if ((c == '}' || c == ']') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

}  // namespace

json parse_json_payload(std::span<const std::uint8_t> payload, const char* what) {
  if (payload.size() >= 3 && payload[0] == 0xEF && payload[1] == 0xBB && payload[2] == 0xBF) {
    bad(what, "the payload starts with a UTF-8 byte-order mark; JSON payloads carry none");
  }
  if (nesting_depth(payload) > kMaxJsonDepth) {
    bad(what, "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  }
  // The keys seen in each open object, to refuse a key given twice (nlohmann keeps the last).
  std::vector<std::set<std::string>> open;
  std::string twice;
  const json::parser_callback_t on_event = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) {
      open.emplace_back();
    } else if (event == json::parse_event_t::object_end && !open.empty()) {
      open.pop_back();
    } else if (event == json::parse_event_t::key && !open.empty() && twice.empty() &&
               !open.back().insert(parsed.get<std::string>()).second) {
      twice = parsed.get<std::string>();
    }
    return true;
  };
  json j;
  try {
    j = json::parse(payload.begin(), payload.end(), on_event);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1e400
    const auto* p = dynamic_cast<const json::parse_error*>(&e);
    bad(what, "payload is not valid JSON" +
                  (p ? " (at byte " + std::to_string(p->byte) + ")" : std::string(" (a number out of range)")));
  }
  if (!twice.empty()) bad(what, "the key " + excerpt(twice) + " appears twice in one object");
  if (!j.is_object()) bad(what, "payload must be a JSON object");
  return j;
}

std::vector<std::uint8_t> dump_json_payload(const json& j) {
  const std::string s = j.dump(-1, ' ', false, json::error_handler_t::replace);
  return {s.begin(), s.end()};
}

}  // namespace wavebroker::protocol
