#pragma once
// The values an open boundary imposes (paper section 3.1, table 1), given by the caller: the
// horizontal velocity u(z) at a set of levels and, at an inlet, the surface elevation eta_in,
// as a function of time or as two coupling time levels interpolated linearly in time across the
// SPH sub-steps of one coupling step (the coupled loop receives u and eta at t^n and t^{n+1}
// from the wave model and runs several SPH steps in between).
//
//   VelocityProfile   u(z): linear between levels z_k (ascending), clamped outside:
//                       u(z) = u_0 for z <= z_0,  u_{K-1} for z >= z_{K-1},
//                       u_k + (u_{k+1} - u_k) (z - z_k)/(z_{k+1} - z_k) between          [m/s]
//   ZoneValues        one time level: u(z) and eta [m] relative to the still-water level
//                     (eta is used at an inlet only; an outlet extrapolates it, table 1)
//   ZoneValuesSource  ZoneValues at time t: a function of t, or two levels (t0, V0), (t1, V1):
//                       V(t) = (1 - s) V0 + s V1,  s = (t - t0)/(t1 - t0) clamped to [0, 1]
//                     exact at both ends (s = 0 gives 1 V0 + 0 V1 = V0 bit for bit, s = 1 gives
//                     V1), held constant outside [t0, t1] (a late sub-step never extrapolates).
//                     The two levels must have the same z levels (each u_k is interpolated in
//                     time at fixed z_k; the wave model's interface levels do not move).
//
// Errors: a profile with no level, levels not strictly ascending or sizes that differ, levels
// of different z, t1 <= t0, or non-finite values raise InputError naming what is wrong.

#include <functional>
#include <vector>

namespace wavebroker::sph {

struct VelocityProfile {
  std::vector<double> z;  ///< levels [m], strictly ascending, at least one
  std::vector<double> u;  ///< horizontal velocity at each level [m/s]

  /// u(z) [m/s], linear in z between levels, clamped outside (see the header).
  double at(double z_m) const;
  /// Throws InputError (prefixed with where) when the profile is malformed.
  void validate(const char* where) const;
  /// A uniform profile u(z) = u_m_s [m/s] (one level at z = 0).
  static VelocityProfile uniform(double u_m_s);
};

struct ZoneValues {
  VelocityProfile u;   ///< horizontal velocity u(z) [m/s]
  double eta = 0.0;    ///< surface elevation above the still-water level [m] (inlets)
};

class ZoneValuesSource {
 public:
  using Function = std::function<ZoneValues(double t)>;

  /// Constant values (validated).
  explicit ZoneValuesSource(ZoneValues constant);
  /// Values as a function of t [s] (validated at each call).
  explicit ZoneValuesSource(Function f);

  /// Two coupling time levels t0 < t1 [s]; replaces whatever the source held. Throws InputError
  /// on t1 <= t0, malformed profiles or profiles on different z levels.
  void set_levels(double t0, ZoneValues v0, double t1, ZoneValues v1);

  /// The values at t [s] (see the header).
  ZoneValues at(double t) const;

  /// The interpolation weight s in [0, 1] at t for two levels (0 for a function source).
  double weight(double t) const;

 private:
  Function f_;
  bool levels_ = false;
  double t0_ = 0.0, t1_ = 0.0;
  ZoneValues v0_, v1_;
};

}  // namespace wavebroker::sph
