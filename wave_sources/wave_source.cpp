#include "wave_sources/wave_source.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/format.hpp"

namespace wavebroker::waves {

void require_in_water(double z, double eta, double depth, const char* what) {
  constexpr double kRoundOff = 1e-12;  // [m]
  if (z > eta + kRoundOff || z < -depth - kRoundOff) {
    throw std::domain_error(std::string(what) + ": z = " + number_text(z) +
                            " m is outside the water column [" + number_text(-depth) + ", " +
                            number_text(eta) + "] m");
  }
}

std::size_t WaveSource::u_profile(double x, std::span<const double> z, double t,
                                  std::span<double> out) const {
  const double surface = eta(x, t);
  std::size_t above = 0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (z[i] > surface) ++above;
    out[i] = u(x, std::min(z[i], surface), t);
  }
  return above;
}

}  // namespace wavebroker::waves
