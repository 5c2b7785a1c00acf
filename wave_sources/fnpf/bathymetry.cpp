#include "wave_sources/fnpf/bathymetry.hpp"

#include <algorithm>
#include <cmath>

#include "common/format.hpp"
#include "common/json_fields.hpp"

namespace wavebroker::waves::fnpf {

double Bathymetry::operator()(double at) const {
  if (at <= x.front()) return h.front();
  if (at >= x.back()) return h.back();
  const auto j = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  const double f = (at - x[j - 1]) / (x[j] - x[j - 1]);
  return h[j - 1] + f * (h[j] - h[j - 1]);
}

double Bathymetry::max_depth() const { return *std::max_element(h.begin(), h.end()); }
double Bathymetry::min_depth() const { return *std::min_element(h.begin(), h.end()); }

Bathymetry make_bathymetry(const nlohmann::json& spec, double depth, const std::string& path) {
  const JsonFields f(spec, path);
  const std::string kind = f.string("kind");
  Bathymetry b;
  if (kind == "flat") {
    f.only({"kind"});
    b.x = {0.0};
    b.h = {depth};
  } else if (kind == "table") {
    f.only({"kind", "x", "h"});
    b.x = f.numbers("x", 100000);
    b.h = f.numbers("h", 100000);
    if (b.x.empty() || b.x.size() != b.h.size()) {
      f.fail("h", "needs as many values as \"x\" (" + std::to_string(b.x.size()) + "), at least one");
    }
    for (std::size_t j = 0; j < b.x.size(); ++j) {
      if (!std::isfinite(b.x[j]) || (j > 0 && !(b.x[j] > b.x[j - 1]))) {
        f.fail("x", "must be finite and strictly increasing (entry " + std::to_string(j) + ")");
      }
      if (!(b.h[j] > 0.0) || !std::isfinite(b.h[j])) {
        f.fail("h", "depths must be positive and finite (entry " + std::to_string(j) + ")");
      }
    }
  } else if (kind == "slope") {
    f.only({"kind", "x0", "x1", "h1"});
    const double x0 = f.number("x0"), x1 = f.number("x1"), h1 = f.number("h1");
    if (!(x1 > x0)) f.fail("x1", "must be greater than x0");
    if (!(h1 > 0.0)) f.fail("h1", "must be a positive depth [m]");
    b.x = {x0, x1};
    b.h = {depth, h1};
  } else if (kind == "beji_battjes") {
    f.only({"kind", "x0"});
    if (std::abs(depth - 0.4) > 1e-9) {
      f.fail("kind", "the Beji & Battjes bar is defined for a 0.4 m deep flume, the scene has " +
                         number_text(depth) + " m");
    }
    const double x0 = f.number_or("x0", 6.0);
    b.x = {x0, x0 + 6.0, x0 + 8.0, x0 + 11.0};
    b.h = {0.4, 0.1, 0.1, 0.4};
  } else {
    f.fail("kind", "unknown bathymetry " + excerpt(kind) + " (flat, table, slope, beji_battjes)");
  }
  return b;
}

}  // namespace wavebroker::waves::fnpf
