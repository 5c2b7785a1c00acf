#pragma once
// Live accuracy checks of a session: how well the SPH domain reproduces the source's waves at
// the client's gauges, summed up once per window (one wave period of the source by default).
//
// Per gauge i and window, with e = eta_measured - eta_target [m] (both at the request's time t):
//   rms_error  = sqrt(mean e^2),  max_error = max |e|                    [m]
//   mean_error = mean e: drift of the mean water level against the source's (for a source whose
//                mean is 0, the running mean of the measured eta)      [m]
//   rms_target = sqrt(mean eta_target^2)                                 [m]
//   H_measured, H_target: mean zero-up-crossing wave height (crest - trough between two
//                successive up-crossings of z = 0) of the waves completed in the window [m]
//   K_D = H_measured / H_target (the paper's K_D, Fig. 4)                 [-]
// and for the inlet gauge WG_in = gauge_x[0]:
//   reflection_in = rms_error[0] / rms_target[0]: the inlet correction signal
//                eta_WG,in - eta_AWAS,in of eq. 15 relative to the target wave, an estimate of
//                the reflection coefficient K_R. It is an upper bound rather than a measurement:
//                any generation error (phase, amplitude, SPH noise) counts as "reflected" too.
// The record also keeps the errors' scale, the SPH smoothing length h (h = 2 dp by default).
// Non-finite measured values (a dry gauge) are counted and left out of every figure.
// A gauge can be given a start time (set_start; the session uses the wave's arrival,
// wave_arrival.hpp): its samples before it are ignored, and its window figures stay NaN with
// samples = 0, and no line is logged for it.
//
// Verdict (check_lines, one short log line per gauge and window): each figure against its
// target (CheckTargets), PASS or FAIL.
//
// Call order: construct once per session; add() once per step in time order; when it returns
// true, last() holds the window just closed. finish() closes a partial window at the end.
// Cost per step: a few floating-point operations per gauge, no allocation.

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "wave_theory/zero_crossing.hpp"

namespace wavebroker::server {

/// Figures of one gauge over one window; NaN where there was nothing to measure.
struct GaugeCheck {
  std::uint64_t samples = 0;     ///< finite measured samples
  std::uint64_t non_finite = 0;  ///< measured samples that were NaN or infinite
  double rms_error = 0.0, max_error = 0.0, mean_error = 0.0, rms_target = 0.0;  ///< [m]
  double H_measured = 0.0, H_target = 0.0;  ///< [m] mean zero-up-crossing heights
  std::uint32_t waves_measured = 0, waves_target = 0;
  double k_d = 0.0;  ///< H_measured / H_target [-]
  double checks_from = 0.0;  ///< [s] the gauge's start time (set_start)
};

/// One closed window: [t_begin, t_end] are its first and last sample times [s].
struct CheckWindow {
  double t_begin = 0.0, t_end = 0.0;
  double h = 0.0;               ///< [m] SPH smoothing length the errors are compared with
  std::vector<GaugeCheck> gauges;
  double reflection_in = 0.0;   ///< [-] estimate, see above; NaN without an inlet gauge
};

class AccuracyMonitor {
 public:
  /// window [s] > 0: length of one check window; h [m] > 0.
  AccuracyMonitor(std::size_t n_gauge, double window, double h);

  /// Measured and target eta [m] at every gauge at time t [s]. Returns true when t opened a new
  /// window, i.e. the previous one closed (then last() holds it); t itself counts in the new one.
  bool add(double t, std::span<const double> measured, std::span<const double> target);
  /// Gauge i's samples before t [s] are ignored (default: none are).
  void set_start(std::size_t i, double t);
  /// Closes the window in progress, if it holds any sample. Returns whether it did.
  bool finish();
  const CheckWindow& last() const { return last_; }

  double window() const { return window_; }
  double h() const { return h_; }
  std::size_t n_gauge() const { return gauges_.size(); }

 private:
  struct Sums {
    std::uint64_t n = 0, non_finite = 0;
    double e2 = 0.0, e = 0.0, max_e = 0.0, target2 = 0.0;
    waves::ZeroUpCrossings measured, target;  // carried across windows
    double start = -std::numeric_limits<double>::infinity();
  };
  void close();

  double window_, h_;
  bool open_ = false;
  double t_begin_ = 0.0, t_last_ = 0.0;
  std::vector<Sums> gauges_;
  CheckWindow last_;
};

/// What a window's figures are held against.
struct CheckTargets {
  // K_D = H_measured / H_imposed (the paper's figures 3-4) within the band the project set as
  // its acceptance target for the incident wave along a coupled SPH domain.
  double k_d_low = 0.95, k_d_high = 1.05;
  // RMS of eta - eta_target over the target's wave height: the project's target for a measured
  // record served into SPH, the loosest eta target it set.
  double rms_over_H_max = 0.10;
};

/// One gauge's figures against the targets; a figure that cannot be formed (no complete wave,
/// no samples) is NaN and neither passes nor fails.
struct GaugeVerdict {
  double k_d = 0.0, rms_over_H = 0.0;  ///< [-]
  bool k_d_pass = false, rms_pass = false;
  bool pass() const;  ///< no figure failed and at least one passed
};
GaugeVerdict gauge_verdict(const GaugeCheck& g, const CheckTargets& targets = {});

/// One short line per checked gauge of the window, named as the protocol names it, e.g.
/// "WG_in t 2.4-3.59 s: K_D 0.982 (0.95-1.05) PASS, RMS 0.031 H (<= 0.1) PASS"; gauges not yet
/// started get none.
std::vector<std::string> check_lines(const CheckWindow& w, const CheckTargets& targets = {});

}  // namespace wavebroker::server
