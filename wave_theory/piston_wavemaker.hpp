#pragma once
// Piston wavemaker signals: the paddle's horizontal displacement X(t) [m] and velocity X'(t) [m/s]
// for a full SPH flume (the reference the coupled short domain is measured against).
//
// First order (Biesel transfer function; Dean & Dalrymple 1991, eq. 6.21):
//
//   H / S = m1 = 2 (cosh 2kd - 1) / (sinh 2kd + 2kd),     X1(t) = (S / 2) sin(omega t)
//
// with k from the linear dispersion relation (dispersion.hpp).
//
// Second order (Madsen 1971, as DualSPHysics writes it: Altomare et al. 2017, Coastal Eng. 127):
// the paddle adds a double-frequency motion that cancels the spurious free second harmonic
//
//   X2(t) = [H^2 / (32 d)] (3 cosh kd / sinh^3 kd - 2 / m1) sin(2 omega t)
//
// X(t) = r(t) (X1 + X2) with the start-up ramp r (ramp.hpp) of ramp_periods T, and
// X'(t) = r X1' + r' X1 + ... exactly (the ramp's own derivative included, so the position the
// particles take and the velocity they carry agree).
//
// From a file (a measured paddle signal, e.g. shared/data/ciemito_wavemaker2d/): X(t) linear
// between the samples (the file's own positions are met exactly), X'(t) linear between central
// differences at the samples (one-sided at the ends), so the velocity has no jumps; before the
// first sample and after the last the paddle holds still at the end value.

#include <string>
#include <vector>

#include "wave_theory/ramp.hpp"
#include "wave_theory/time_series.hpp"

namespace wavebroker::waves {

/// m1 = H / S of a piston of full depth at wavenumber k [rad/m] in depth d [m].
double piston_height_to_stroke(double k, double depth);

/// Amplitude of Madsen's second-order paddle motion X2 [m] (the header), for wave height H [m].
double piston_second_order_amplitude(double H, double k, double depth);

struct RegularPistonSpec {
  double H = 0.0;           ///< [m] target wave height
  double T = 0.0;           ///< [s] period
  double depth = 0.0;       ///< [m] still water depth at the paddle
  double g = 9.81;          ///< [m/s^2]
  int order = 2;            ///< 1 or 2
  double ramp_periods = 2;  ///< ramp length in periods (0: none)
};

class PistonSignal {
 public:
  /// Throws InputError when H, T, depth are not positive or order is not 1 or 2.
  static PistonSignal regular(const RegularPistonSpec& spec);
  /// The samples of a measured paddle displacement; throws InputError with fewer than 2.
  static PistonSignal from_series(const TimeSeries& s);

  double displacement(double t) const;  ///< X(t) [m]
  double velocity(double t) const;      ///< X'(t) [m/s]

  double stroke() const { return stroke_; }      ///< S [m] (regular), else max X - min X
  double second_order() const { return a2_; }    ///< X2's amplitude [m] (regular), else 0
  std::string describe() const { return description_; }

 private:
  enum class Kind { regular, samples } kind_ = Kind::regular;
  double omega_ = 0.0, stroke_ = 0.0, a2_ = 0.0;
  Ramp ramp_;
  std::vector<double> t_, x_, v_;
  std::string description_;
};

}  // namespace wavebroker::waves
