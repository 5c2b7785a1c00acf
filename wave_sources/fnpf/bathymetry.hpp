#pragma once
// Still-water depth h(x) [m] of the FNPF flume, positive down to the bed: a piecewise-linear table
// (x_j, h_j), constant beyond its ends. Analytic shapes (flat, one slope, the submerged bar of
// Beji & Battjes 1993) are tables too; the model takes h, h_x, h_xx at its nodes by finite
// differences of h sampled there, the same operator it uses for everything else.

#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace wavebroker::waves::fnpf {

struct Bathymetry {
  std::vector<double> x;  ///< [m] increasing
  std::vector<double> h;  ///< [m] > 0

  double operator()(double at) const;
  double max_depth() const;
  double min_depth() const;
};

/// From a spec: {"kind": "flat"} (the scene's depth), {"kind": "table", "x": [...], "h": [...]},
/// {"kind": "slope", "x0": .., "x1": .., "h1": ..} (from depth at x0 to h1 at x1) or
/// {"kind": "beji_battjes", "x0": 6} (0.4 m to 0.1 m over x0..x0+6, flat 2 m, back to 0.4 m over
/// 3 m; scaled to the scene's depth 0.4 m only). Throws InputError naming `path`.
Bathymetry make_bathymetry(const nlohmann::json& spec, double depth, const std::string& path);

}  // namespace wavebroker::waves::fnpf
