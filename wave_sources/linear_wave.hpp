#pragma once
// Linear (Airy) regular wave.
//
//   eta = a r(t) cos(theta),                       theta = s k x - omega t + phi
//   u   = s a r(t) omega cosh(k(z+d)) / sinh(kd) cos(theta)
//   w   =   a r(t) omega sinh(k(z+d)) / sinh(kd) sin(theta)
// with a = H/2, s = +1 (towards +x) or -1, omega = 2 pi / T and k from omega^2 = g k tanh(kd)
// (Dean & Dalrymple 1991, ch. 3). Above z = 0 the formulas are used as they are up to the
// surface (no stretching): at linear order the difference is O(a^2).

#include "wave_theory/ramp.hpp"
#include "wave_sources/wave_source.hpp"

namespace wavebroker::waves {

struct LinearWaveParams {
  double H = 0.0;             ///< [m] wave height
  double T = 0.0;             ///< [s] period
  double depth = 0.0;         ///< [m] still water depth d
  double g = 9.81;            ///< [m/s^2]
  double phase = 0.0;         ///< [rad] phi
  int direction = 1;          ///< +1 travels towards +x, -1 towards -x
  double ramp_periods = 0.0;  ///< ramp-up length in periods (0: none)
};

class LinearWave final : public WaveSource {
 public:
  explicit LinearWave(const LinearWaveParams& p);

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

 private:
  double theta(double x, double t) const;
  LinearWaveParams p_;
  double omega_ = 0.0, k_ = 0.0;
  double inv_sinh_kd_ = 0.0;  ///< 1 / sinh(kd), shared by every velocity evaluation
  Ramp ramp_;
};

}  // namespace wavebroker::waves
