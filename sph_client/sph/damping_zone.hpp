#pragma once
// Passive damping zone (DualSPHysics' JDsDamping, Altomare et al. 2017, Coastal Eng. 127): the
// absorbing beach of a full SPH flume. After every step the fluid velocity in the zone is reduced
//
//   v <- v (1 - dt beta f^2),   f = clamp((x - x_begin) / (x_end - x_begin), 0, 1)
//
// (the factor floored at 0), so the reduction grows quadratically from nothing at x_begin to
// beta [1/s] per second at x_end and stays there beyond it. x along the zone's axis (0: x); the
// zone faces either way (x_end < x_begin damps towards -x). beta = 10 is DualSPHysics' redumax.

#include <vector>

#include "sph_client/sph/particles.hpp"

namespace wavebroker::sph {

struct DampingZone {
  double x_begin = 0.0;  ///< [m] where the damping starts (f = 0)
  double x_end = 0.0;    ///< [m] where it is full (f = 1)
  double beta = 10.0;    ///< [1/s] largest relative reduction rate
  int axis = 0;          ///< coordinate the zone runs along

  /// The factor f^2's weight at coordinate s: 0 before x_begin, 1 beyond x_end.
  double weight(double s) const;
  /// Applies the reduction to the fluid particles of P for a step of dt [s].
  template <int D>
  void apply(Particles<D>& P, double dt) const;
};

}  // namespace wavebroker::sph
