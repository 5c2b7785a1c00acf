#include "wave_sources/linear_wave.hpp"

#include <cmath>
#include <numbers>

#include "wave_theory/dispersion.hpp"

namespace wavebroker::waves {

LinearWave::LinearWave(const LinearWaveParams& p) : p_(p) {
  omega_ = 2.0 * std::numbers::pi / p_.T;
  k_ = solve_dispersion(omega_, p_.depth, p_.g);
  inv_sinh_kd_ = 1.0 / std::sinh(k_ * p_.depth);
  ramp_ = Ramp{0.0, p_.ramp_periods * p_.T};
}

double LinearWave::theta(double x, double t) const {
  return p_.direction * k_ * x - omega_ * t + p_.phase;
}

double LinearWave::wavelength() const { return 2.0 * std::numbers::pi / k_; }

double LinearWave::eta(double x, double t) const {
  return 0.5 * p_.H * ramp_(t) * std::cos(theta(x, t));
}

double LinearWave::u(double x, double z, double t) const {
  require_in_water(z, eta(x, t), p_.depth, "airy u");
  const double a = 0.5 * p_.H * ramp_(t);
  return p_.direction * a * omega_ * std::cosh(k_ * (z + p_.depth)) * inv_sinh_kd_ *
         std::cos(theta(x, t));
}

double LinearWave::w(double x, double z, double t) const {
  require_in_water(z, eta(x, t), p_.depth, "airy w");
  const double a = 0.5 * p_.H * ramp_(t);
  return a * omega_ * std::sinh(k_ * (z + p_.depth)) * inv_sinh_kd_ *
         std::sin(theta(x, t));
}

std::size_t LinearWave::u_profile(double x, std::span<const double> z, double t,
                                  std::span<double> out) const {
  const double a = 0.5 * p_.H * ramp_(t);
  const double cos_theta = std::cos(theta(x, t));
  const double surface = a * cos_theta;
  const double amplitude = p_.direction * a * omega_ * inv_sinh_kd_ * cos_theta;
  std::size_t above = 0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    double zi = z[i];
    if (zi > surface) {
      zi = surface;
      ++above;
    }
    if (zi < -p_.depth) require_in_water(zi, surface, p_.depth, "airy u_profile");  // throws
    out[i] = amplitude * std::cosh(k_ * (zi + p_.depth));
  }
  return above;
}

nlohmann::json LinearWave::describe() const {
  return {{"kind", "airy"},       {"H", p_.H},
          {"T", p_.T},            {"depth", p_.depth},
          {"g", p_.g},            {"phase", p_.phase},
          {"direction", p_.direction}, {"ramp_periods", p_.ramp_periods},
          {"wavelength", wavelength()}, {"kd", k_ * p_.depth}};
}

}  // namespace wavebroker::waves
