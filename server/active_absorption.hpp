#pragma once
// Active absorption at the open boundaries (Verbrugghe et al. 2019, section 4, eqs. 15-16): the
// velocities the broker serves are corrected by G = sqrt(g/d) times the difference between the
// elevation the client measured at its gauges and the source's own elevation there.
//
//   u_in (z, t) = u_1(z, t) - [eta_WG,in   - eta_AWAS,in ] sqrt(g/d)     (eq. 15)
//   u_out(z, t) = u_2(z, t) - [eta_AWAS,out - eta_WG,out ] sqrt(g/d)     (eq. 16)
//
// u_1, u_2 [m/s]: the source's velocity at the inlet and outlet levels; eta_WG [m]: measured at
// WG_in = gauge_x[0] and WG_out = gauge_x[1]; eta_AWAS [m]: the source at the same gauges; g
// [m/s^2], d [m] the scene's gravity and still water depth. The correction is the same at every
// level. Both equations are written for waves running from the inlet towards +x; when the
// scene's outlet lies at smaller x than its inlet, the sign of both corrections flips (u > 0 is
// then outflow at the inlet and inflow at the outlet).
//
// Timing. Step request k carries eta_WG measured at its time t; the reply holds u at t + dt. The
// error e = eta_WG - eta_AWAS is formed at t, with eta_AWAS(t) from the previous reply (or the
// welcome), so both terms are at the same instant and an incident wave cancels exactly; the
// correction is then applied to u(t + dt): it lags one coupling step, as in DualSPHysics, where
// the gauge is read after the step it corrects.
//
// Start. No correction while the source's start-up ramp runs (DualSPHysics' startawas defaults
// to the ramp time): the gauges then see the wave front still travelling in.
//
// Missing readings. A NaN eta_WG (the SPH gauge found no water) skips that boundary's
// correction for the step, and is counted.
//
// Call order: construct once per session; correct() once per step, in step order.

#include <cstdint>
#include <span>
#include <vector>

namespace wavebroker::server {

class ActiveAbsorption {
 public:
  /// One step's outcome: the velocity added at every level of each line [m/s].
  struct Correction {
    double du_in = 0.0;
    double du_out = 0.0;
    bool applied = false;  ///< some boundary was corrected (the reply's absorption flag)
  };

  /// g [m/s^2], depth d [m] > 0; direction +1 when the outlet lies downstream (+x) of the inlet.
  ActiveAbsorption(double g, double depth, int direction = +1);

  /// eta_gauge: measured at the request's time t (at least WG_in and WG_out); eta_awas: the
  /// source at the same gauges and the same t; source_ramping: whether the source's ramp-up
  /// still runs. Corrects u_in and u_out in place (the reply's values at t + dt) and returns what
  /// was added.
  Correction correct(std::span<const double> eta_gauge, std::span<const double> eta_awas,
                     bool source_ramping, std::vector<double>& u_in, std::vector<double>& u_out);

  std::uint64_t corrected_steps() const { return corrected_; }
  std::uint64_t skipped_non_finite() const { return skipped_; }  ///< boundary-steps skipped
  double gain() const { return gain_; }  ///< G = sqrt(g/d) [1/s]

 private:
  double gain_;  ///< G [1/s]
  double sign_;  ///< +1 / -1 from the flume's direction
  std::uint64_t corrected_ = 0, skipped_ = 0;
};

}  // namespace wavebroker::server
