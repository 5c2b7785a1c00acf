#pragma once
// Stokes regular waves of order 2, 3 or 5 following Fenton (1985), J. Waterway Port Coastal
// Ocean Eng. 111(2), 216-234 (notation of Fenton 1990, "Nonlinear wave theories", The Sea 9):
//
//   k eta = sum_j b_j cos(j theta),   theta = s k x - omega t + phase,  eps = kH/2
//   u = s [ ubar1 + C0 sqrt(g/k) sum_j j a_j cosh(j k (z + d)) cos(j theta) ]
//   w =          C0 sqrt(g/k) sum_j j a_j sinh(j k (z + d)) sin(j theta)
// with b_j = sum_i eps^i B_ij and a_j = sum_i eps^i A_ij truncated at i <= order
// (B11 = 1, B33 = -B31, B51 = -(B53 + B55)). d is the mean depth, eta is measured from the mean
// level, s = +1 (towards +x) or -1.
//
// The wavenumber solves the dispersion relation for the given period (Fenton 1990, eq. 41):
//   omega / k = c = ubar1 + sqrt(g/k) (C0 + eps^2 C2 + eps^4 C4)
// and the mean current is fixed by one of two criteria:
//   eulerian:        ubar1 = U (zero Eulerian mean current for U = 0; most codes' default)
//   mass_transport:  ubar2 = U, ubar1 = ubar2 + sqrt(g/k) (eps^2 D2 + eps^4 D4) / kd
//                    (zero depth-mean mass transport for U = 0: right for a closed flume).
// Truncation: the speed terms C2, C4 enter from orders 3 and 5 (so order 2 keeps
// omega^2 = g k tanh kd, the classical second-order result); the flux terms D2 (O(eps^2)) from
// order 2, D4 from order 5. The ramp r(t) scales eta and both velocities (current included), so
// nothing jumps at t = 0.

#include "wave_sources/mean_current.hpp"
#include "wave_theory/ramp.hpp"
#include "wave_sources/stokes_coefficients.hpp"
#include "wave_sources/wave_source.hpp"

namespace wavebroker::waves {

struct StokesParams {
  int order = 5;              ///< 2, 3 or 5
  double H = 0.0;             ///< [m] wave height
  double T = 0.0;             ///< [s] period
  double depth = 0.0;         ///< [m] mean depth d
  double g = 9.81;            ///< [m/s^2]
  double phase = 0.0;         ///< [rad]; 0 puts a crest at x = 0 at t = 0
  int direction = 1;          ///< +1 towards +x, -1 towards -x
  double ramp_periods = 0.0;  ///< ramp-up length in periods
  MeanCurrent current = MeanCurrent::eulerian;
  double current_value = 0.0;  ///< [m/s] the prescribed ubar1 (eulerian) or ubar2 (mass_transport)
};

class StokesWave final : public WaveSource {
 public:
  /// Solves the dispersion relation; throws std::runtime_error if it does not converge.
  explicit StokesWave(const StokesParams& p);

  double eta(double x, double t) const override;
  double u(double x, double z, double t) const override;
  double w(double x, double z, double t) const override;
  std::size_t u_profile(double x, std::span<const double> z, double t,
                        std::span<double> out) const override;
  bool ramping(double t) const override { return ramp_.active(t); }
  nlohmann::json describe() const override;
  double depth() const override { return p_.depth; }
  std::optional<double> period() const override { return p_.T; }

  double wavenumber() const { return k_; }
  double wavelength() const;
  double celerity() const { return omega_ / k_; }
  double ubar1() const { return ubar1_; }  ///< [m/s] Eulerian mean current
  double ubar2() const { return ubar2_; }  ///< [m/s] depth-mean mass-transport velocity

 private:
  void set_wavenumber(double k);
  double theta(double x, double t) const;
  /// Wave part of u or w at one level, given cos/sin(j theta) for j = 1..5.
  double velocity(double z, const double* cs, bool vertical) const;

  StokesParams p_;
  double omega_ = 0.0, k_ = 0.0, eps_ = 0.0;
  double ubar1_ = 0.0, ubar2_ = 0.0;
  double u0_ = 0.0;     ///< [m/s] C0 sqrt(g/k)
  double b_[6] = {};    ///< surface harmonics b_j, j = 1..5 (b_[0] unused)
  double a_[6] = {};    ///< velocity harmonics a_j
  StokesCoefficients c_{};
  Ramp ramp_;
};

}  // namespace wavebroker::waves
