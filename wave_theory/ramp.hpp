#pragma once
// Start-up ramp: r(t) = (1 - cos(pi (t - t0) / T_r)) / 2 for t0 <= t < t0 + T_r, 0 before, 1 after.
// Smooth (C1) so that the imposed velocities start without a jump in acceleration.

namespace wavebroker::waves {

struct Ramp {
  double t0 = 0.0;        ///< [s] start of the ramp
  double duration = 0.0;  ///< [s] T_r; 0 means no ramp

  double operator()(double t) const;
  bool active(double t) const { return duration > 0.0 && t < t0 + duration; }
};

}  // namespace wavebroker::waves
