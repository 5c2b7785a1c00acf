#include "common/format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <new>

namespace wavebroker {

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc()) return "?";
  std::size_t digits = 0;  // significant digits of the mantissa
  bool leading = true;
  for (const char* c = buf; c != end && *c != 'e'; ++c) {
    if (*c < '0' || *c > '9') continue;
    if (leading && *c == '0') continue;
    leading = false;
    ++digits;
  }
  if (digits <= 10) return std::string(buf, end);
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string excerpt(std::string_view text, std::size_t max_bytes) {
  std::string out = "\"";
  const std::size_t n = text.size() < max_bytes ? text.size() : max_bytes;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c >= 0x7F) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  out += '"';
  if (n < text.size()) out += "...";
  return out;
}

std::string user_message(const std::exception& e, std::string_view doing) {
  if (dynamic_cast<const std::bad_alloc*>(&e)) {
    return "out of memory while " + std::string(doing) +
           ": the input asks for more memory than this machine can give (check its sizes)";
  }
  return e.what();
}

}  // namespace wavebroker
