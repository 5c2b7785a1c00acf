#pragma once
// Active absorption at the open boundaries (Verbrugghe et al. 2019, section 4, eqs. 15-16): the
// velocities the broker serves are corrected by a gain G times the difference between the
// elevation the client measured at its gauges and the source's own elevation there.
//
//   u_in (z, t) = u_1(z, t) - [eta_WG,in   - eta_AWAS,in ] G     (eq. 15)
//   u_out(z, t) = u_2(z, t) - [eta_AWAS,out - eta_WG,out ] G     (eq. 16)
//
// Gain. The paper's G = sqrt(g/d) is the shallow-water one. A buffer zone that moves the whole
// water column with one velocity is a piston, and linear piston theory (Dean & Dalrymple 1991,
// eq. 6.21: H/S = 4 sinh^2 kd / (sinh 2kd + 2kd)) says which uniform velocity amplitude U
// absorbs a wave of amplitude a exactly: U / a = omega (sinh 2kd + 2kd) / (4 sinh^2 kd) (the
// "piston" gain, at the source's period). It tends to sqrt(g/d) as kd -> 0 and to omega / 2 in
// deep water; at the paper's flume (d = 0.4 m, T = 1.2 s, linear kd = 1.30) it is 4.22 1/s
// against sqrt(g/d) = 4.95 1/s, so the shallow-water gain over-corrects by 17 % and, for a
// uniform error wave, reflects (1.17 - 1) / (1.17 + 1) = 8 % of it. Measured in that flume
// (docs/validation/open_boundaries.md), the piston gain did not lower the reflection (6.5 %
// against 5.7 % with sqrt(g/d)): something else limits it there. Without a period (a source without "T" or "Tp") the
// piston gain falls back to sqrt(g/d). The gain is fixed at the session's start: a swapped-in
// source of another period keeps it.
//
// Depth profile ("linear" gain). An error wave of the source's period leaving the domain moves
// the water column with the linear wave's profile, u(z) = eta omega cosh k(z + d) / sinh kd
// (z up from still water), not with one velocity. The "linear" gain gives each level that
// factor, G(z) = omega cosh k(z + d) / sinh kd (levels above still water take z = 0's, the
// bed's below the bed), so that the boundary moves as that wave would: 6.08 1/s at the still
// water level and 3.08 1/s at the bed in the paper's flume (linear kd = 1.30 at T = 1.2 s),
// depth mean omega / kd = c / d = 4.03 1/s (what gain() and the recorded du report). Without a
// period it falls back to sqrt(g/d) at every level, like the piston gain.
//
// u_1, u_2 [m/s]: the source's velocity at the inlet and outlet levels; eta_WG [m]: measured at
// WG_in = gauge_x[0] and WG_out = gauge_x[1]; eta_AWAS [m]: the source at the same gauges; g
// [m/s^2], d [m] the scene's gravity and still water depth. The correction is uniform over depth
// except with the "linear" gain.
// Both equations are written for waves running from the inlet towards +x; when the scene's
// outlet lies at smaller x than its inlet, the sign of both corrections flips (u > 0 is then
// outflow at the inlet and inflow at the outlet).
//
// Timing. Step request k carries eta_WG measured at its time t; the reply holds u at t + dt. The
// error e = eta_WG - eta_AWAS is formed at t, with eta_AWAS(t) from the previous reply (or the
// welcome), so both terms are at the same instant and an incident wave cancels exactly; the
// correction is then applied to u(t + dt). It therefore lags one coupling step, as in
// DualSPHysics, where the gauge is read after the step it corrects.
//
// Filter. An optional first-order low-pass with time constant tau acts on e (that is, on the
// measured and the target signal alike, so the incident wave still cancels instead of being
// phase-shifted against its target): e_f += (1 - exp(-dt/tau)) (e - e_f), exact for e constant
// over the step. tau = 0: no filter, e_f = e. e_f starts at 0 when the correction starts.
//
// Delay. An error wave leaving the domain passes the gauge first and reaches the buffer zone,
// where the correction acts, |x_gauge - x_boundary| / c later (likewise a reflected wave at the
// inlet). With delay D > 0 the correction applied after the request at t uses e(t - D),
// linearly interpolated between the requests' errors; none is made before the record reaches
// back that far. "travel_time" sets D per boundary to |gauge_x - x| / c - dt_c (c: the linear
// phase speed at the source's period and the scene's depth, dt_c: the coupling step, which the
// one-step lag above already adds; not below 0); without a period it falls back to 0 with a
// warning. In the paper's flume (T = 1.2 s, d = 0.4 m: c = 1.614 m/s) with d_WG = 0.16 m that is
// 0.16 / 1.614 - 0.01 = 0.089 s: without it the correction leads the error wave arriving at the
// zone by 0.099 s, 30 deg of its phase. The paper applies e(t) (D = 0, the default).
//
// Start. Before start_time (of the measurement t) no correction is made; without a start_time
// none is made while the source's ramp-up runs (like DualSPHysics' startawas, which defaults to
// the ramp time).
//
// Missing readings. A non-finite eta_WG (NaN: the SPH gauge found no water) skips that
// boundary's correction for the step (the filter state is kept), and is counted.
//
// Call order: construct once per session; correct() once per step, in step order.

#include <array>
#include <cstdint>
#include <deque>
#include <span>
#include <utility>
#include <vector>

#include "protocol/messages.hpp"

namespace wavebroker::server {

class ActiveAbsorption {
 public:
  /// One step's outcome: the velocity added at every level of each line [m/s].
  struct Correction {
    double du_in = 0.0;   ///< with the "linear" gain: the depth mean (gain() times the error)
    double du_out = 0.0;
    bool applied = false;  ///< some boundary was corrected (the reply's absorption flag)
  };

  /// g [m/s^2], depth d [m]; direction +1 when the outlet lies downstream (+x) of the inlet;
  /// period [s] of the source for the piston gain (0: unknown, then sqrt(g/d)).
  /// delay [s]: D of the inlet and of the outlet correction (absorption_delays).
  /// z_in, z_out [m]: the lines' levels, up from still water (only the "linear" gain reads them;
  /// u_in and u_out passed to correct() then have one value per level).
  ActiveAbsorption(const protocol::AbsorptionSettings& settings, double g, double depth,
                   int direction = +1, double period = 0.0, std::array<double, 2> delay = {0.0, 0.0},
                   std::span<const double> z_in = {}, std::span<const double> z_out = {});

  /// eta_gauge: measured at time t (the request); eta_awas: the source at the same gauges and
  /// the same t; dt: [s] since the previous call (the request's dt); source_ramping: whether the
  /// source's ramp-up still runs (used when no start_time is set). Corrects u_in and u_out in
  /// place (the reply's values at t + dt) and returns what was added.
  Correction correct(double t, double dt, std::span<const double> eta_gauge,
                     std::span<const double> eta_awas, bool source_ramping,
                     std::vector<double>& u_in, std::vector<double>& u_out);

  std::uint64_t corrected_steps() const { return corrected_; }
  std::uint64_t skipped_non_finite() const { return skipped_; }  ///< boundary-steps skipped
  double gain() const { return c_; }  ///< G [1/s] (the "linear" gain: its depth mean)
  /// G at level j of the inlet (k = 0) or outlet (k = 1) line [1/s].
  double gain_at(std::size_t k, std::size_t j) const;
  const std::array<double, 2>& delay() const { return delay_; }  ///< D in, out [s]
  /// Whether the piston or linear gain was asked for but no period was known (G = sqrt(g/d) then).
  bool gain_without_period() const { return gain_without_period_; }
  const protocol::AbsorptionSettings& settings() const { return settings_; }

 private:
  /// First-order low-pass of one boundary's error signal e [m].
  struct LowPass {
    double value = 0.0;
    double update(double e, double dt, double tau);
  };

  protocol::AbsorptionSettings settings_;
  bool gain_without_period_ = false;
  double c_;              ///< G [1/s]: eqs. 15-16's factor
  /// The "linear" gain's G(z_j) / c_ per level of the inlet [0] and outlet [1] line; empty: 1.
  std::array<std::vector<double>, 2> profile_;
  double sign_;           ///< +1 / -1 from the flume's direction
  /// The errors of the last requests, to read e(t - D) from.
  struct DelayLine {
    std::deque<std::pair<double, double>> samples;  // (t, e)
    /// Stores (t, e) and returns e at t - delay (e itself for delay 0; NaN before the record).
    double shifted(double t, double e, double delay);
  };

  LowPass in_, out_;
  DelayLine in_line_, out_line_;
  std::array<double, 2> delay_;
  std::uint64_t corrected_ = 0, skipped_ = 0;
};

/// The piston gain omega (sinh 2kd + 2kd) / (4 sinh^2 kd) [1/s] for angular frequency omega
/// [rad/s], depth d [m], gravity g [m/s^2] (k from the linear dispersion relation).
double piston_absorption_gain(double omega, double depth, double g);

/// The linear wave's horizontal velocity per unit elevation at level z [m, up from still water;
/// clamped to [-depth, 0]]: omega cosh k(z + d) / sinh kd [1/s] (k from the dispersion relation).
double linear_absorption_gain(double omega, double depth, double g, double z);

/// D of each boundary [s] for settings (see "Delay" above), the inlet (k = 0) and the outlet
/// (k = 1): settings.delay[k], or with delay_travel_time[k] |gauge_x[k] - x_k| / c - dt_coupling
/// (not below 0), c the linear phase speed at `period` [s] in scene.depth; there period <= 0
/// gives 0 and sets no_period.
std::array<double, 2> absorption_delays(const protocol::AbsorptionSettings& settings,
                                        const protocol::Scene& scene, double period,
                                        bool& no_period);

}  // namespace wavebroker::server
