#include "wave_sources/stokes_wave.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "common/format.hpp"
#include "wave_theory/dispersion.hpp"

namespace wavebroker::waves {

StokesWave::StokesWave(const StokesParams& p) : p_(p) {
  if (p_.order != 2 && p_.order != 3 && p_.order != 5) {
    throw std::invalid_argument("StokesWave: order must be 2, 3 or 5");
  }
  omega_ = 2.0 * std::numbers::pi / p_.T;
  ramp_ = Ramp{0.0, p_.ramp_periods * p_.T};
  // Newton on F(k) = omega - k c(k), from the linear wavenumber, derivative by central
  // differences (F is smooth in k; 6-10 iterations to round-off).
  double k = solve_dispersion(omega_, p_.depth, p_.g);
  auto F = [this](double kk) {
    set_wavenumber(kk);
    return omega_ - kk * (ubar1_ + u0_ / c_.C0 * (c_.C0 + (p_.order >= 3 ? eps_ * eps_ * c_.C2 : 0.0) +
                                                   (p_.order >= 5 ? std::pow(eps_, 4) * c_.C4 : 0.0)));
  };
  bool converged = false;
  for (int it = 0; it < 60 && !converged; ++it) {
    const double h = 1e-6 * k;
    const double dF = (F(k + h) - F(k - h)) / (2.0 * h);
    const double step = F(k) / dF;
    if (!std::isfinite(step)) break;
    k -= step;
    converged = std::abs(step) <= 1e-14 * k;
  }
  if (!converged || !(k > 0.0)) {
    throw std::runtime_error("Stokes dispersion relation did not converge (H = " +
                             number_text(p_.H) + " m, T = " + number_text(p_.T) + " s)");
  }
  set_wavenumber(k);
}

void StokesWave::set_wavenumber(double k) {
  k_ = k;
  const double kd = k * p_.depth;
  c_ = stokes_coefficients(kd);
  eps_ = 0.5 * k * p_.H;
  const double e = eps_, e2 = e * e, e3 = e2 * e, e4 = e3 * e, e5 = e4 * e;
  const int n = p_.order;
  // Surface harmonics (Fenton 1985, eq. 14)
  b_[1] = e + (n >= 3 ? e3 * c_.B31 : 0.0) - (n >= 5 ? e5 * (c_.B53 + c_.B55) : 0.0);
  b_[2] = e2 * c_.B22 + (n >= 5 ? e4 * c_.B42 : 0.0);
  b_[3] = n >= 3 ? -e3 * c_.B31 + (n >= 5 ? e5 * c_.B53 : 0.0) : 0.0;
  b_[4] = n >= 5 ? e4 * c_.B44 : 0.0;
  b_[5] = n >= 5 ? e5 * c_.B55 : 0.0;
  // Velocity-potential harmonics (Fenton 1985, eqs. 12-13)
  a_[1] = e * c_.A11 + (n >= 3 ? e3 * c_.A31 : 0.0) + (n >= 5 ? e5 * c_.A51 : 0.0);
  a_[2] = e2 * c_.A22 + (n >= 5 ? e4 * c_.A42 : 0.0);
  a_[3] = n >= 3 ? e3 * c_.A33 + (n >= 5 ? e5 * c_.A53 : 0.0) : 0.0;
  a_[4] = n >= 5 ? e4 * c_.A44 : 0.0;
  a_[5] = n >= 5 ? e5 * c_.A55 : 0.0;
  const double root = std::sqrt(p_.g / k);
  u0_ = c_.C0 * root;
  const double flux = e2 * c_.D2 + (n >= 5 ? e4 * c_.D4 : 0.0);  // q sqrt(k^3/g) = -flux
  if (p_.current == MeanCurrent::eulerian) {
    ubar1_ = p_.current_value;
    ubar2_ = ubar1_ - root * flux / kd;
  } else {
    ubar2_ = p_.current_value;
    ubar1_ = ubar2_ + root * flux / kd;
  }
}

double StokesWave::wavelength() const { return 2.0 * std::numbers::pi / k_; }

double StokesWave::theta(double x, double t) const {
  return p_.direction * k_ * x - omega_ * t + p_.phase;
}

double StokesWave::eta(double x, double t) const {
  const double th = theta(x, t);
  double s = 0.0;
  for (int j = 1; j <= 5; ++j) s += b_[j] * std::cos(j * th);
  return ramp_(t) * s / k_;
}

double StokesWave::velocity(double z, const double* cs, bool vertical) const {
  const double y = z + p_.depth;  // up from the bed
  // cosh(j k y), sinh(j k y) from powers of e^{ky}: one exp per level instead of five cosh
  // (kd <= 50 is enforced, so e^{5 k y} stays far from overflow).
  const double e = std::exp(k_ * y), inv = 1.0 / e;
  double up = 1.0, down = 1.0, s = 0.0;
  for (int j = 1; j <= 5; ++j) {
    up *= e;
    down *= inv;
    s += j * a_[j] * 0.5 * (vertical ? up - down : up + down) * cs[j];
  }
  return u0_ * s;
}

double StokesWave::u(double x, double z, double t) const {
  require_in_water(z, eta(x, t), p_.depth, "stokes u");
  const double th = theta(x, t);
  double cs[6];
  for (int j = 1; j <= 5; ++j) cs[j] = std::cos(j * th);
  return p_.direction * ramp_(t) * (ubar1_ + velocity(z, cs, false));
}

double StokesWave::w(double x, double z, double t) const {
  require_in_water(z, eta(x, t), p_.depth, "stokes w");
  const double th = theta(x, t);
  double sn[6];
  for (int j = 1; j <= 5; ++j) sn[j] = std::sin(j * th);
  return ramp_(t) * velocity(z, sn, true);
}

std::size_t StokesWave::u_profile(double x, std::span<const double> z, double t,
                                  std::span<double> out) const {
  const double th = theta(x, t);
  const double r = ramp_(t);
  double cs[6];
  double surface = 0.0;
  for (int j = 1; j <= 5; ++j) {
    cs[j] = std::cos(j * th);
    surface += b_[j] * cs[j];
  }
  surface *= r / k_;
  std::size_t above = 0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    double zi = z[i];
    if (zi > surface) {
      zi = surface;
      ++above;
    }
    if (zi < -p_.depth) require_in_water(zi, surface, p_.depth, "stokes u_profile");  // throws
    out[i] = p_.direction * r * (ubar1_ + velocity(zi, cs, false));
  }
  return above;
}

nlohmann::json StokesWave::describe() const {
  return {{"kind", "stokes" + std::to_string(p_.order)},
          {"H", p_.H},
          {"T", p_.T},
          {"depth", p_.depth},
          {"g", p_.g},
          {"phase", p_.phase},
          {"direction", p_.direction},
          {"ramp_periods", p_.ramp_periods},
          {"current", p_.current == MeanCurrent::eulerian ? "eulerian" : "mass_transport"},
          {"current_value", p_.current_value},
          {"wavelength", wavelength()},
          {"kd", k_ * p_.depth},
          {"celerity", celerity()},
          {"ubar1", ubar1_},
          {"ubar2", ubar2_},
          {"crest", (b_[1] + b_[2] + b_[3] + b_[4] + b_[5]) / k_},     // eta at theta = 0
          {"trough", (-b_[1] + b_[2] - b_[3] + b_[4] - b_[5]) / k_}};  // eta at theta = pi
}

}  // namespace wavebroker::waves
