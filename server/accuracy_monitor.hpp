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
// Errors are also reported relative to the SPH smoothing length h (h = 2 dp by default).
// Non-finite measured values (a dry gauge) are counted and left out of every figure.
// A gauge can be given a start time (set_start; the session uses the wave's arrival,
// wave_arrival.hpp): its samples before it are ignored, and its window figures stay NaN with
// samples = 0, which check_warnings does not warn about.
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

/// One log line for a window: "WG0: rms 1.2 mm = 0.06 h, max ..., K_D 0.98, drift +0.1 mm; ...".
std::string check_summary(const CheckWindow& w);
/// What is wrong in a window (empty: nothing): errors above h, non-finite readings or figures.
std::vector<std::string> check_warnings(const CheckWindow& w);

}  // namespace wavebroker::server
