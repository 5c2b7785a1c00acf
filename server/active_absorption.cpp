#include "server/active_absorption.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>

#include "wave_theory/dispersion.hpp"

namespace wavebroker::server {

double ActiveAbsorption::LowPass::update(double e, double dt, double tau) {
  if (tau <= 0.0) return value = e;
  value += (1.0 - std::exp(-dt / tau)) * (e - value);  // exact for e constant over dt
  return value;
}

double ActiveAbsorption::DelayLine::shifted(double t, double e, double delay) {
  if (delay <= 0.0) return e;
  samples.emplace_back(t, e);
  const double want = t - delay;
  // Keep the last sample at or before `want` and everything after it.
  while (samples.size() >= 2 && samples[1].first <= want) samples.pop_front();
  if (samples.front().first > want) return std::numeric_limits<double>::quiet_NaN();
  const auto& [ta, ea] = samples[0];
  const auto& [tb, eb] = samples[1];  // exists: the newest sample is at t > want
  return ea + (want - ta) / (tb - ta) * (eb - ea);
}

std::array<double, 2> absorption_delays(const protocol::AbsorptionSettings& settings,
                                        const protocol::Scene& scene, double period,
                                        bool& no_period) {
  no_period = false;
  std::array<double, 2> d = settings.delay;
  const bool known = period > 0.0 && std::isfinite(period);
  const double omega = known ? 2.0 * std::numbers::pi / period : 0.0;
  const double c = known ? omega / waves::solve_dispersion(omega, scene.depth, scene.g) : 0.0;
  const double x[2] = {scene.inlet.x, scene.outlet.x};
  for (std::size_t k = 0; k < 2; ++k) {
    if (!settings.delay_travel_time[k]) continue;
    d[k] = 0.0;
    if (!known) {
      no_period = true;
    } else if (k < scene.gauge_x.size()) {
      d[k] = std::max(0.0, std::abs(scene.gauge_x[k] - x[k]) / c - scene.dt_coupling);
    }
  }
  return d;
}

double piston_absorption_gain(double omega, double depth, double g) {
  const double kd = waves::solve_dispersion(omega, depth, g) * depth;
  if (kd > 300.0) return 0.5 * omega;  // deep water: (sinh 2kd + 2kd) / (4 sinh^2 kd) -> 1/2
  const double s = std::sinh(kd);
  return omega * (std::sinh(2.0 * kd) + 2.0 * kd) / (4.0 * s * s);
}

double linear_absorption_gain(double omega, double depth, double g, double z) {
  const double k = waves::solve_dispersion(omega, depth, g);
  const double zc = std::clamp(z, -depth, 0.0);
  // cosh k(z + d) / sinh kd written with exponentials of non-positive arguments: no overflow in
  // deep water, where it tends to e^{kz}.
  return omega * (std::exp(k * zc) + std::exp(-k * (zc + 2.0 * depth))) /
         (1.0 - std::exp(-2.0 * k * depth));
}

ActiveAbsorption::ActiveAbsorption(const protocol::AbsorptionSettings& settings, double g,
                                   double depth, int direction, double period,
                                   std::array<double, 2> delay, std::span<const double> z_in,
                                   std::span<const double> z_out)
    : settings_(settings),
      c_(std::sqrt(g / depth)),
      sign_(direction < 0 ? -1.0 : 1.0),
      delay_(delay) {
  assert(g > 0.0 && depth > 0.0);
  using protocol::AbsorptionGain;
  if (settings.gain == AbsorptionGain::given) c_ = settings.gain_value;
  const bool known = period > 0.0 && std::isfinite(period);
  const double omega = known ? 2.0 * std::numbers::pi / period : 0.0;
  if (settings.gain == AbsorptionGain::piston || settings.gain == AbsorptionGain::linear) {
    gain_without_period_ = !known;
  }
  if (settings.gain == AbsorptionGain::piston && known) {
    c_ = piston_absorption_gain(omega, depth, g);
  }
  if (settings.gain == AbsorptionGain::linear && known) {
    c_ = omega / (waves::solve_dispersion(omega, depth, g) * depth);  // the depth mean of G(z)
    const std::span<const double> z[2] = {z_in, z_out};
    for (std::size_t k = 0; k < 2; ++k) {
      for (double zj : z[k]) profile_[k].push_back(linear_absorption_gain(omega, depth, g, zj) / c_);
    }
  }
}

double ActiveAbsorption::gain_at(std::size_t k, std::size_t j) const {
  assert(k < 2);
  return j < profile_[k].size() ? c_ * profile_[k][j] : c_;
}

ActiveAbsorption::Correction ActiveAbsorption::correct(double t, double dt,
                                                       std::span<const double> eta_gauge,
                                                       std::span<const double> eta_awas,
                                                       bool source_ramping,
                                                       std::vector<double>& u_in,
                                                       std::vector<double>& u_out) {
  Correction c;
  const bool active = settings_.start_time ? t >= *settings_.start_time : !source_ramping;
  if (!active) return c;
  // e = eta_WG - eta_AWAS [m] at gauge i, filtered; a missing (NaN) reading skips boundary i.
  // With a delay D, e(t - D) from the record of earlier errors (none before it reaches back).
  auto error = [&](std::size_t i, LowPass& filter, DelayLine& line, double& du, double sign) {
    assert(i < eta_gauge.size() && i < eta_awas.size());
    const double e = eta_gauge[i] - eta_awas[i];
    if (!std::isfinite(e)) {
      ++skipped_;
      return;
    }
    const double e_d = line.shifted(t, e, delay_[i]);
    if (!std::isfinite(e_d)) return;
    du = sign * c_ * filter.update(e_d, dt, settings_.filter_time);
    c.applied = true;
  };
  // eq. 15: u_in = u_1 - (eta_WG,in - eta_AWAS,in) sqrt(g/d)
  if (settings_.inlet) error(0, in_, in_line_, c.du_in, -sign_);
  // eq. 16: u_out = u_2 - (eta_AWAS,out - eta_WG,out) sqrt(g/d) = u_2 + (eta_WG,out - eta_AWAS,out) sqrt(g/d)
  if (settings_.outlet) error(1, out_, out_line_, c.du_out, +sign_);
  // The same at every level, or with the "linear" gain shaped by G(z_j) / G.
  const auto add = [](std::vector<double>& u, double du, const std::vector<double>& profile) {
    if (du == 0.0) return;
    assert(profile.empty() || profile.size() == u.size());
    for (std::size_t j = 0; j < u.size(); ++j) u[j] += profile.empty() ? du : du * profile[j];
  };
  add(u_in, c.du_in, profile_[0]);
  add(u_out, c.du_out, profile_[1]);
  if (c.applied) ++corrected_;
  return c;
}

}  // namespace wavebroker::server
