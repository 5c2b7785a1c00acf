#include "wave_theory/ramp.hpp"

#include <cmath>
#include <numbers>

namespace wavebroker::waves {

double Ramp::operator()(double t) const {
  if (duration <= 0.0 || t >= t0 + duration) return 1.0;
  if (t <= t0) return 0.0;
  return 0.5 * (1.0 - std::cos(std::numbers::pi * (t - t0) / duration));
}

}  // namespace wavebroker::waves
