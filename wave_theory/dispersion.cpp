#include "wave_theory/dispersion.hpp"

#include <cmath>
#include <stdexcept>

namespace wavebroker::waves {

double solve_dispersion(double omega, double depth, double g) {
  if (!(omega > 0.0) || !(depth > 0.0) || !(g > 0.0) || !std::isfinite(omega) ||
      !std::isfinite(depth) || !std::isfinite(g)) {
    throw std::invalid_argument("solve_dispersion: omega, depth and g must be positive and finite");
  }
  // Dimensionless form: find y = kd with F(y) = y tanh(y) - s = 0, s = omega^2 d / g.
  const double s = omega * omega * depth / g;
  double y = s / std::pow(std::tanh(std::pow(s, 0.75)), 2.0 / 3.0);  // Fenton & McKee (1990)
  for (int it = 0; it < 50; ++it) {
    const double th = std::tanh(y);
    const double f = y * th - s;
    const double df = th + y * (1.0 - th * th);
    const double step = f / df;
    y -= step;
    if (std::abs(step) <= 1e-15 * y) break;
  }
  return y / depth;
}

}  // namespace wavebroker::waves
