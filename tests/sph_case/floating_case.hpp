#pragma once
// The floating-body tests' tank case and table helpers (test_floating_bodies*.cpp).

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/csv_table.hpp"

namespace wavebroker::sph::floating_case {

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81, kRho0 = 1000.0, kDp = 0.02;

using Table = testing_support::CsvTable;
inline testing_support::CsvTable read_csv(const std::string& path) {
  return testing_support::read_csv_table(path);
}

inline double mean_after(const std::vector<double>& t, const std::vector<double>& v, double t0) {
  double s = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= t0) {
      s += v[i];
      ++n;
    }
  }
  return n > 0 ? s / n : NAN;
}

// A tank `width` wide, its walls 0.3 m above the water of `depth`, and one body (its JSON spliced
// in).
inline nlohmann::json tank_case(double width, double depth, double t_end, const std::string& body) {
  char buf[2048];
  std::snprintf(buf, sizeof buf, R"({
    "name": "floating", "dp": %g,
    "time": {"t_end": %g},
    "geometry": {
      "fluid": [{"shape": "box", "lower": [0, 0], "upper": [%g, %g]}],
      "walls": [{"shape": "tank", "lower": [0, 0], "upper": [%g, %g], "layers": 4}]
    },
    "bodies": [%s],
    "output": {"gauges_every": 0.01, "diagnostics_every": 0.05, "progress_every": 0}
  })", kDp, t_end, width, depth, width, depth + 0.3, body.c_str());
  return nlohmann::json::parse(buf);
}

}  // namespace wavebroker::sph::floating_case
