#pragma once
// Irregular long-crested sea: linear superposition of N components of a JONSWAP or
// Pierson–Moskowitz spectrum (discretisation in wave_spectrum.hpp).
//
//   eta(x, t) = r(t) sum_i a_i cos(theta_i),        theta_i = s k_i x - omega_i t + phi_i
//   u(x,z,t)  = r(t) s sum_i a_i omega_i cosh(k_i z~) / sinh(k_i d) cos(theta_i)
//   w(x,z,t)  = r(t)   sum_i a_i omega_i sinh(k_i z~) / sinh(k_i d) sin(theta_i)
// with s = +1 / -1 the direction of travel, k_i from omega_i^2 = g k_i tanh(k_i d), r(t) the
// start-up ramp (ramp.hpp) and Wheeler (1970) stretching of the vertical coordinate:
//   z~ = z' + d,   z' = d (z - eta) / (d + eta),
// which maps the wetted column [-d, eta] onto [-d, 0], so that the surface gets the linear
// theory's z = 0 value instead of the exponentially growing extrapolation above a crest
// (Wheeler 1970, J. Petroleum Technology 22(3), 359-367). Stretching is applied to u
// and w alike; it makes the field divergence-free only to leading order: du/dx + dw/dz is
// O(eta/d, k a) relative to k a omega (see the continuity test).
//
// Numerically cosh(k z~)/sinh(kd) is evaluated as P + Q and sinh(k z~)/sinh(kd) as P - Q with
//   P = e^{k(z~ - d)} / (1 - e^{-2kd}),   Q = e^{-k(z~ + d)} / (1 - e^{-2kd}),
// whose exponents are never positive: no overflow for short components in deep water.

#include <cstdint>
#include <optional>
#include <vector>

#include "common/json_fields.hpp"
#include "wave_theory/ramp.hpp"
#include "wave_sources/wave_source.hpp"
#include "wave_sources/wave_spectrum.hpp"

namespace wavebroker::waves {

enum class SpectrumShape { jonswap, pierson_moskowitz };

struct IrregularWaveParams {
  SpectrumShape shape = SpectrumShape::jonswap;
  double Hs = 0.0;               ///< [m] significant wave height of the analytic spectrum
  double Tp = 0.0;               ///< [s] peak period
  double gamma = 3.3;            ///< [-] JONSWAP peak enhancement (forced to 1 for PM)
  std::size_t components = 256;  ///< N
  std::uint64_t seed = 1;        ///< random frequencies within the bins and phases
  std::optional<double> f_min;   ///< [Hz] band start; default kDefaultFMinOverFp / Tp
  std::optional<double> f_max;   ///< [Hz] band end; default kDefaultFMaxOverFp / Tp
  double depth = 0.0;            ///< [m] still water depth d
  double g = 9.81;               ///< [m/s^2]
  int direction = 1;             ///< +1 travels towards +x, -1 towards -x
  double ramp_time = 0.0;        ///< [s] start-up ramp length (0: none)
};

class IrregularWave final : public WaveSource {
 public:
  explicit IrregularWave(const IrregularWaveParams& p);

  double eta(double x, double t) const override;
  double u(double x, double z, double t) const override;
  double w(double x, double z, double t) const override;
  /// cos(theta_i) once per call; the vertical factors P, Q of every component are carried from
  /// level to level by multiplying with e^{-+k_i dz~} (levels visited from the top down, so a
  /// factor that underflows stays correctly ~0; components whose factor has fallen below e^-40
  /// drop out); the step factors are recomputed only when the level spacing changes. Uniformly
  /// spaced levels thus cost N cosines, ~2N exponentials and 64 N multiply-adds per 64 levels;
  /// unevenly spaced ones N exponentials per level.
  std::size_t u_profile(double x, std::span<const double> z, double t,
                        std::span<double> out) const override;
  bool ramping(double t) const override { return ramp_.active(t); }
  nlohmann::json describe() const override;
  double depth() const override { return p_.depth; }
  std::optional<double> period() const override { return p_.Tp; }  ///< the peak period

  const std::vector<WaveComponent>& components() const { return components_; }
  const std::vector<double>& wavenumbers() const { return k_; }  ///< [rad/m] k_i
  double f_min() const { return f_min_; }                       ///< [Hz] band used
  double f_max() const { return f_max_; }                       ///< [Hz]
  /// 4 sqrt(m0) of the discretised components [m] (a little below Hs: band cut-off).
  double discretised_Hs() const;

 private:
  double theta(std::size_t i, double x, double t) const;
  /// Wheeler-stretched height above the bed, z~ = (z + d) d / (d + eta) [m].
  double stretched(double z, double eta) const;

  IrregularWaveParams p_;
  double f_min_ = 0.0, f_max_ = 0.0;
  std::vector<WaveComponent> components_;
  // Structure of arrays of what the hot loops need, per component i:
  std::vector<double> k_;        ///< [rad/m] wavenumber
  std::vector<double> sk_;       ///< [rad/m] s k_i
  std::vector<double> omega_;    ///< [rad/s]
  std::vector<double> phase_;    ///< [rad]
  std::vector<double> a_;        ///< [m] amplitude
  std::vector<double> a_omega_;  ///< [m/s] a_i omega_i
  std::vector<double> p_top_;    ///< P at z~ = d: 1 / (1 - e^{-2kd})
  std::vector<double> q_top_;    ///< Q at z~ = d: e^{-2kd} / (1 - e^{-2kd})
  std::vector<double> q_bed_;    ///< e^{-kd} / (1 - e^{-2kd}): Q = q_bed e^{-k z~}
  std::size_t n_q_ = 0;          ///< components 0 .. n_q_-1 have kd <= 40, i.e. a Q above e^-40
  Ramp ramp_;
};

/// Builds an IrregularWave from its spec, e.g. {"kind": "irregular", "Hs": 0.08, "Tp": 1.2}.
/// Keys (defaults): kind "irregular"; spectrum "jonswap" | "pm" ("jonswap"); Hs [m] and Tp [s]
/// (required, Hs/d <= 0.78); gamma (3.3 for jonswap, 1 <= gamma <= 10; absent or 1 for pm);
/// components (256, 16 .. 4096); seed (1); f_min, f_max [Hz] (0.5/Tp, 3/Tp; must bracket 1/Tp);
/// direction 1 | -1 (1); ramp_time [s] (0); depth (scene depth; must agree). Throws InputError
/// naming the key. `depth` and `g` come from the client's scene.
WaveSourcePtr make_irregular(const JsonFields& f, double depth, double g);

}  // namespace wavebroker::waves
