#include "server/active_absorption.hpp"

#include <cassert>
#include <cmath>

namespace wavebroker::server {

ActiveAbsorption::ActiveAbsorption(double g, double depth, int direction)
    : gain_(std::sqrt(g / depth)), sign_(direction < 0 ? -1.0 : 1.0) {
  assert(g > 0.0 && depth > 0.0);
}

ActiveAbsorption::Correction ActiveAbsorption::correct(std::span<const double> eta_gauge,
                                                       std::span<const double> eta_awas,
                                                       bool source_ramping,
                                                       std::vector<double>& u_in,
                                                       std::vector<double>& u_out) {
  Correction c;
  if (source_ramping) return c;
  assert(eta_gauge.size() >= 2 && eta_awas.size() >= 2);
  // du = sign G e with e = eta_WG - eta_AWAS [m] at gauge i; a missing (NaN) reading skips it.
  const auto correction = [&](std::size_t i, double sign, double& du) {
    const double e = eta_gauge[i] - eta_awas[i];
    if (!std::isfinite(e)) {
      ++skipped_;
      return;
    }
    du = sign * gain_ * e;
    c.applied = true;
  };
  // eq. 15: u_in = u_1 - (eta_WG,in - eta_AWAS,in) G
  correction(0, -sign_, c.du_in);
  // eq. 16: u_out = u_2 - (eta_AWAS,out - eta_WG,out) G = u_2 + (eta_WG,out - eta_AWAS,out) G
  correction(1, +sign_, c.du_out);
  for (double& u : u_in) u += c.du_in;
  for (double& u : u_out) u += c.du_out;
  if (c.applied) ++corrected_;
  return c;
}

}  // namespace wavebroker::server
