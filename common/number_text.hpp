#pragma once
// Numbers in messages: six significant digits, no trailing zeros ("0.02", "1.41421", "2.0006e+08"),
// where std::to_string would print "0.020000" or "200060004.000000".

#include <string>

#include <fmt/format.h>

namespace wavebroker {

inline std::string number_text(double v) { return fmt::format("{:.6g}", v); }

}  // namespace wavebroker
