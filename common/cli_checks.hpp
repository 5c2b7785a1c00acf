#pragma once
// CLI11 checks for the programs' number options, whose messages name the value and the range in
// plain words (CLI11's own PositiveNumber prints the whole double range with %f). Included by the
// programs' main.cpp only (they link CLI11).

#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

#include "common/format.hpp"

namespace wavebroker::cli {

/// A validator from a check of the parsed number (true: accepted) and the words for its range.
template <class Accept>
CLI::Validator number_check(Accept accept, const std::string& range, const std::string& words) {
  return CLI::Validator(
      [accept, words](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end == s.c_str() || *end != '\0') return "expected a number, got " + excerpt(s, 32);
        if (!std::isfinite(v) || !accept(v)) return "expected " + words + ", got " + s;  // a number
        return {};
      },
      range);
}

/// A finite number > 0.
inline CLI::Validator positive() {
  return number_check([](double v) { return v > 0.0; }, "> 0", "a positive number");
}

/// A finite number >= 0.
inline CLI::Validator non_negative() {
  return number_check([](double v) { return v >= 0.0; }, ">= 0", "a number >= 0");
}

/// A finite number in [lo, hi].
inline CLI::Validator in_range(double lo, double hi) {
  const std::string range = "[" + number_text(lo) + ", " + number_text(hi) + "]";
  return number_check([lo, hi](double v) { return v >= lo && v <= hi; }, range, "a number in " + range);
}

}  // namespace wavebroker::cli
