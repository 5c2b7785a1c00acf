#pragma once
// Steady stream-function (Fourier approximation) wave of Rienecker & Fenton (1981) in the
// formulation of Fenton (1988, "The numerical solution of steady water wave problems",
// Comput. Geosci. 14(3):357-368), solved by Newton's method with height stepping.
//
// In the frame moving with the wave (X = k(x - ct), Y = k(z + d) up from the bed, all quantities
// made dimensionless with k and g) the flow is
//   psi(X, Y) = -ubar Y + sum_{j=1..N} B_j sinh(jY)/cosh(jD) cos(jX),          D = kd      (S1)
//   U = d psi/dY = -ubar + sum j B_j cosh(jY)/cosh(jD) cos(jX)                               (S2)
//   V = -d psi/dX =        sum j B_j sinh(jY)/cosh(jD) sin(jX)                               (S3)
// which satisfies Laplace's equation and psi = 0 on the bed for any B_j. The free surface
// Y = k eta(X) (eta here from the bed) must be a streamline and have constant Bernoulli head:
//   psi(X, k eta) = -Q                                   (kinematic surface condition)      (S4)
//   (U^2 + V^2)/2 + k eta = R                            (dynamic surface condition)        (S5)
// imposed at the N+1 collocation points X_m = m pi / N, m = 0..N (crest to trough).
// Velocities are in units sqrt(g/k), Q in sqrt(g/k^3), R in g/k.
//
// Mean currents (Fenton 1988; Fenton 1990, "Nonlinear wave theories", The Sea 9):
//   c = ubar1 + ubar          (ubar1: Eulerian mean current at a fixed point)
//   c = ubar2 + Q/d           (ubar2: depth-mean mass-transport velocity)
// The "eulerian" criterion (Fenton's criterion 1) fixes ubar1 (zero by default: no mean
// current); "mass_transport" (criterion 2) fixes ubar2 (zero: no net flux, right for a closed
// flume, where a return current ubar1 < 0 appears).
//
// Fixed frame used by StreamFunctionWave (z up from the mean water level, bed at z = -d):
//   theta = s k x - omega t + phi,   omega = 2 pi / T = c k,   s = direction (+1 or -1)
//   eta(x, t) = sum_{j=0..N} E_j cos(j theta)/k - d
//   u(x, z, t) = s [ubar1 + sqrt(g/k) sum j B_j cosh(jk(z+d))/cosh(jkd) cos(j theta)]
//   w(x, z, t) =        sqrt(g/k) sum j B_j sinh(jk(z+d))/cosh(jkd) sin(j theta)
// i.e. u = s (c + U), w = V with X = theta; crest at theta = 0. The ramp r(t) scales eta and
// both velocities, the mean current ubar1 included, so that nothing jumps at t = 0.

#include <array>
#include <string>
#include <vector>

#include "common/json_fields.hpp"
#include "wave_theory/ramp.hpp"
#include "wave_sources/mean_current.hpp"
#include "wave_sources/wave_source.hpp"

namespace wavebroker::waves {

/// Most Fourier modes a stream-function wave may use.
inline constexpr int kStreamFunctionMaxModes = 64;

struct FourierWaveInput {
  double H = 0.0;           ///< [m] wave height, crest to trough
  double T = 0.0;           ///< [s] period; used when wavelength == 0
  double wavelength = 0.0;  ///< [m] lambda; when > 0 it is given instead of T (T is solved for)
  double depth = 0.0;       ///< [m] mean depth d
  double g = 9.81;          ///< [m/s^2]
  int N = 20;               ///< Fourier modes (4..64)
  MeanCurrent criterion = MeanCurrent::eulerian;  ///< which mean current is prescribed
  double current = 0.0;     ///< [m/s] value of the prescribed mean current
  int height_steps = 0;     ///< 0: automatic, 1 + ceil(20 (H/H_max)^2), at least 2
};

/// The converged solution of (S1)-(S5) plus the closing conditions, dimensional where a unit is
/// given, dimensionless (Fenton's k, g scaling) otherwise.
struct FourierSolution {
  double depth = 0.0;       ///< [m] d
  double g = 0.0;           ///< [m/s^2]
  int N = 0;
  double H = 0.0;           ///< [m]
  double k = 0.0;           ///< [rad/m] wavenumber
  double wavelength = 0.0;  ///< [m]
  double T = 0.0;           ///< [s] period seen at a fixed point
  double c = 0.0;           ///< [m/s] celerity
  double ubar = 0.0;        ///< [m/s] mean fluid speed in the wave frame
  double ubar1 = 0.0;       ///< [m/s] Eulerian mean current
  double ubar2 = 0.0;       ///< [m/s] depth-mean mass-transport velocity
  double Q = 0.0;           ///< [m^2/s] volume flux in the wave frame
  double R = 0.0;           ///< [m^2/s^2] Bernoulli constant, elevation from the bed
  std::vector<double> B;    ///< B_1..B_N (B[j-1] = B_j), dimensionless, eq. (S1)
  std::vector<double> E;    ///< E_0..E_N: k eta(X) = sum E_j cos(jX), eta from the bed
  std::vector<double> k_eta_nodes;  ///< k eta at the collocation points X_m = m pi/N
  int height_steps = 0;     ///< height steps used
  int iterations = 0;       ///< Newton iterations, all steps together
  double residual = 0.0;    ///< largest |residual| of the 2N+10 equations at the end

  // Dimensionless wave-frame fields (for checks): X = k(x - ct), Y = k(z + d).
  double psi(double X, double Y) const;  ///< (S1), units sqrt(g/k^3)
  double U(double X, double Y) const;    ///< (S2), units sqrt(g/k)
  double V(double X, double Y) const;    ///< (S3), units sqrt(g/k)
  double k_eta(double X) const;          ///< k times the surface height above the bed
};

/// Solves the steady-wave problem for `in` by Newton's method with height stepping.
/// Throws std::invalid_argument for impossible input (non-positive H, d, g, T/lambda, N outside
/// 4..64) and std::runtime_error when Newton does not converge (the message says at which
/// height step, after how many iterations, with what residual).
FourierSolution solve_fourier_wave(const FourierWaveInput& in);

struct StreamFunctionWaveParams {
  FourierWaveInput wave;      ///< H, T or wavelength, depth, g, N, current criterion and value
  double phase = 0.0;         ///< [rad] phi
  int direction = 1;          ///< +1 travels towards +x, -1 towards -x
  double ramp_periods = 0.0;  ///< ramp-up length in periods (0: none)
};

class StreamFunctionWave final : public WaveSource {
 public:
  /// Solves the wave (see solve_fourier_wave, whose exceptions it passes on).
  explicit StreamFunctionWave(const StreamFunctionWaveParams& p);

  double eta(double x, double t) const override;
  double u(double x, double z, double t) const override;
  double w(double x, double z, double t) const override;
  std::size_t u_profile(double x, std::span<const double> z, double t,
                        std::span<double> out) const override;
  bool ramping(double t) const override { return ramp_.active(t); }
  nlohmann::json describe() const override;
  double depth() const override { return s_.depth; }

  const FourierSolution& solution() const { return s_; }
  double wavenumber() const { return s_.k; }
  double wavelength() const { return s_.wavelength; }
  std::optional<double> period() const override { return s_.T; }
  double celerity() const { return s_.c; }

 private:
  /// cos(j theta), sin(j theta) for j = 0..N at (x, t), and the ramp factor.
  struct Phase {
    std::array<double, kStreamFunctionMaxModes + 1> cos_j, sin_j;
    double ramp = 1.0;
  };
  Phase phase_at(double x, double t) const;
  double eta_of(const Phase& ph) const;
  /// Ramped fixed-frame velocity at height z [m] for a given phase; which = 0: u, 1: w.
  double velocity(const Phase& ph, double z, int which) const;

  StreamFunctionWaveParams p_;
  FourierSolution s_;
  double omega_ = 0.0;            ///< [rad/s]
  double velocity_scale_ = 0.0;   ///< sqrt(g/k) [m/s]
  std::vector<double> inv_denominator_;  ///< 1/(1 + exp(-2 j kd)), j = 0..N
  Ramp ramp_;
};

/// Builds a "streamfunction" source from its spec (keys: kind, H, T, depth, N, current,
/// current_value, phase, direction, ramp_periods). `depth` and `g` are the scene's.
/// Throws InputError naming the key for unknown keys, impossible values, waves beyond the
/// breaking limits and non-convergence.
WaveSourcePtr make_streamfunction(const JsonFields& f, double depth, double g);

}  // namespace wavebroker::waves
