#pragma once
// Replay of measured flume data (spec kind "replay"), in one of two modes.
//
// eta mode (a gauge record eta_g(t) measured at x = x_g): LINEAR TRANSFER of the record's spectral
// components to any x. The record is resampled to its median step dt, its mean removed, multiplied
// by a cosine (Tukey) taper of length T_tp at both ends, zero-padded to M >= 2N samples (so that
// content shifted by up to one record length does not wrap round into the record's span) and
// Fourier transformed, X_n = sum_j eta_j e^{-2 pi i n j / M}. The components with f_n = n / (M dt)
// inside [f_min, f_max] are kept as free linear waves:
//
//   eta(x, t) = r(t) sum_n a_n cos(theta_n),   theta_n = s k_n (x - x_g) - omega_n t + phi_n
//   u(x,z,t)  = r(t) s sum_n a_n omega_n cosh(k_n z~) / sinh(k_n d) cos(theta_n)
//   w(x,z,t)  = r(t)   sum_n a_n omega_n sinh(k_n z~) / sinh(k_n d) sin(theta_n)
//
// with a_n = 2 |X_n| / M, phi_n = omega_n t_0 - arg X_n (so that at x = x_g the sum is the
// band-passed, tapered record), omega_n = 2 pi f_n, k_n from omega_n^2 = g k_n tanh(k_n d)
// (dispersion.hpp), s = +1 for waves travelling towards +x, -1 towards -x, and Wheeler (1970)
// stretching z~ = (z + d) d / (d + eta), which maps the wetted column [-d, eta] onto [0, d] above
// the bed (Wheeler 1970, J. Petroleum Technology 22(3); DNV-RP-C205 §3.3.3). The linear-wave
// formulas are those of Dean & Dalrymple (1991), ch. 3. cosh(k z~)/sinh(kd) and sinh(k z~)/sinh(kd)
// are evaluated as P + Q and P - Q, P = e^{k(z~-d)} / (1 - e^{-2kd}), Q = e^{-k(z~+d)} /
// (1 - e^{-2kd}): exponents never positive, no overflow for short components.
//
// Outside the record's span [t_0, t_1] the source is ZERO. r(t) is a cosine envelope that rises
// from 0 at t_0 to 1 at t_0 + T_tp and falls back to 0 at t_1 (Ramp's shape, ramp.hpp), so that
// nothing jumps at the ends at any x (away from x_g the transferred waves do not vanish by
// themselves at t_0 and t_1). Inside the first and last T_tp of the span the field is therefore
// scaled down; at x_g it is the record times the taper twice there.
//
// Reflections in the record (the beach, a structure) are transferred as if they travelled in the
// direction s, and bound harmonics of nonlinear waves as free waves: that, not the numerics, sets
// the accuracy on real flume data (see the CIEMito test).
//
// paddle mode (a piston's displacement X(t)): the source imposes the paddle's own velocity
// uniformly over the depth at every x, u(x, z, t) = dX/dt (centred differences
// (X_{i+1} - X_{i-1}) / (2 dt), one-sided at the two ends, linear in t between samples), with
// eta = 0 and w = 0: what a piston-driven SPH inlet needs. No spectral filtering and no taper;
// zero outside the record's span.

#include <optional>
#include <string>
#include <vector>

#include "common/file_access.hpp"
#include "common/json_fields.hpp"
#include "wave_theory/time_series.hpp"
#include "wave_sources/wave_source.hpp"

namespace wavebroker::waves {

enum class ReplayInput { eta, paddle };

struct ReplayParams {
  ReplayInput input = ReplayInput::eta;
  double depth = 0.0;           ///< [m] still water depth d
  double g = 9.81;              ///< [m/s^2]
  double x_gauge = 0.0;         ///< [m] x_g, where the record was measured (eta mode)
  int direction = 1;            ///< s: +1 waves travel towards +x, -1 towards -x (eta mode)
  std::optional<double> f_min;  ///< [Hz] default 1 / record duration
  std::optional<double> f_max;  ///< [Hz] default default_f_max()
  std::optional<double> taper;  ///< [s] T_tp; default min(1 / f_peak, 5 % of the record)
  std::string file;             ///< for describe()
  std::string column;           ///< for describe()
};

class ReplayWave final : public WaveSource {
 public:
  /// `measured` as read by read_text_series / read_hdf5_series (times increasing, >= 4 samples).
  /// Parameters are checked by make_replay; here an impossible one throws std::invalid_argument.
  ReplayWave(const TimeSeries& measured, const ReplayParams& p);

  double eta(double x, double t) const override;
  double u(double x, double z, double t) const override;
  double w(double x, double z, double t) const override;
  /// cos(theta_n) once per call, then per level the sum over components of a_n omega_n (P + Q).
  std::size_t u_profile(double x, std::span<const double> z, double t,
                        std::span<double> out) const override;
  bool ramping(double t) const override;
  nlohmann::json describe() const override;
  double depth() const override { return p_.depth; }

  /// Default upper band limit [Hz]: the frequency where k d = pi (the deep-water limit, L = 2 d),
  /// but at least 1.5 f_peak, and at most the Nyquist frequency 1 / (2 dt). Shorter components do
  /// not feel the bed; in a flume record they are mostly bound harmonics of the main wave and
  /// gauge noise, which a linear transfer would carry at the wrong (free-wave) speed.
  static double default_f_max(double depth, double g, double f_peak, double nyquist);

  std::size_t component_count() const { return a_.size(); }
  double t_start() const { return record_.t0; }     ///< [s] t_0
  double t_end() const { return record_.t_end(); }  ///< [s] t_1
  double f_min() const { return f_min_; }           ///< [Hz] band used
  double f_max() const { return f_max_; }           ///< [Hz]
  double f_peak() const { return f_peak_; }         ///< [Hz] largest component in the band
  double taper() const { return taper_; }           ///< [s] T_tp
  /// The resampled record (eta mode: before mean removal and taper; paddle: displacement X).
  const UniformSeries& record() const { return record_; }
  /// [m/s] dX/dt at time t (paddle mode; 0 in eta mode and outside the span).
  double paddle_velocity(double t) const;

 private:
  void build_components(const std::vector<double>& tapered);
  double envelope(double t) const;  ///< r(t)
  double stretched(double z, double eta) const;
  double theta(std::size_t n, double x, double t) const;

  ReplayParams p_;
  UniformSeries record_;
  DataProblems problems_;
  std::string location_word_;
  double mean_ = 0.0;  ///< [m] removed from the record
  double f_min_ = 0.0, f_max_ = 0.0, f_peak_ = 0.0, df_ = 0.0, taper_ = 0.0;
  std::size_t fft_size_ = 0;
  // Per component n: wavenumber s k_n, omega_n, phi_n, a_n, a_n omega_n, 1 / (1 - e^{-2 k_n d}).
  std::vector<double> sk_, k_, omega_, phase_, a_, a_omega_, inv_denominator_;
  std::vector<double> velocity_;  ///< paddle mode: dX/dt at the samples [m/s]
};

/// Builds a ReplayWave from its spec (keys in the .cpp and docs/wave_sources.md); reads the file.
/// The file is opened under `files` (a client's name: beneath the operator's --data-dir).
WaveSourcePtr make_replay(const JsonFields& f, double depth, double g, const FileAccess& files);

}  // namespace wavebroker::waves
