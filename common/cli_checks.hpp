#pragma once
// CLI11 checks for the programs' number options, whose messages name the value and the range in
// plain words (CLI11's own PositiveNumber prints the whole double range with %f). Included by the
// programs' main.cpp only (they link CLI11).

#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

#include "common/format.hpp"

namespace wavebroker::cli {

/// A finite number > 0.
inline CLI::Validator positive() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end == s.c_str() || *end != '\0') return "expected a number, got " + excerpt(s, 32);
        if (!(v > 0.0) || !std::isfinite(v)) return "expected a positive number, got " + s;
        return {};
      },
      "> 0");
}

/// A finite number >= 0.
inline CLI::Validator non_negative() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end == s.c_str() || *end != '\0') return "expected a number, got " + excerpt(s, 32);
        if (!(v >= 0.0) || !std::isfinite(v)) return "expected a number >= 0, got " + s;
        return {};
      },
      ">= 0");
}

/// A finite number in [lo, hi].
inline CLI::Validator in_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end == s.c_str() || *end != '\0') return "expected a number, got " + excerpt(s, 32);
        if (!(v >= lo && v <= hi)) {
          return "expected a number in [" + number_text(lo) + ", " + number_text(hi) + "], got " + s;
        }
        return {};
      },
      "[" + number_text(lo) + ", " + number_text(hi) + "]");
}

}  // namespace wavebroker::cli
