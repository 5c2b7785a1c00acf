#include "wave_theory/piston_wavemaker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "common/input_error.hpp"
#include "wave_theory/dispersion.hpp"

namespace wavebroker::waves {

double piston_height_to_stroke(double k, double depth) {
  const double kd2 = 2.0 * k * depth;
  return 2.0 * (std::cosh(kd2) - 1.0) / (std::sinh(kd2) + kd2);
}

double piston_second_order_amplitude(double H, double k, double depth) {
  const double kd = k * depth;
  const double s = std::sinh(kd);
  return H * H / (32.0 * depth) *
         (3.0 * std::cosh(kd) / (s * s * s) - 2.0 / piston_height_to_stroke(k, depth));
}

PistonSignal PistonSignal::regular(const RegularPistonSpec& spec) {
  if (!(spec.H > 0.0) || !(spec.T > 0.0) || !(spec.depth > 0.0) || !(spec.g > 0.0) ||
      !std::isfinite(spec.H + spec.T + spec.depth + spec.g)) {
    throw InputError("piston: H, T, depth and g must be positive numbers");
  }
  if (spec.order != 1 && spec.order != 2) throw InputError("piston: order must be 1 or 2");
  if (!(spec.ramp_periods >= 0.0) || !std::isfinite(spec.ramp_periods)) {
    throw InputError("piston: ramp_periods must be a number >= 0");
  }
  PistonSignal p;
  p.kind_ = Kind::regular;
  p.omega_ = 2.0 * std::numbers::pi / spec.T;
  const double k = solve_dispersion(p.omega_, spec.depth, spec.g);
  p.stroke_ = spec.H / piston_height_to_stroke(k, spec.depth);
  p.a2_ = spec.order == 2 ? piston_second_order_amplitude(spec.H, k, spec.depth) : 0.0;
  p.ramp_ = Ramp{0.0, spec.ramp_periods * spec.T};
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "piston, order %d: H = %g m, T = %g s, d = %g m, kd = %.4g, stroke S = %.6g m, "
                "second-order amplitude %.4g m, ramp %g s",
                spec.order, spec.H, spec.T, spec.depth, k * spec.depth, p.stroke_, p.a2_,
                p.ramp_.duration);
  p.description_ = buf;
  return p;
}

PistonSignal PistonSignal::from_series(const TimeSeries& s) {
  if (s.t.size() < 2 || s.t.size() != s.v.size()) {
    throw InputError("piston: " + s.origin + " needs at least 2 samples");
  }
  PistonSignal p;
  p.kind_ = Kind::samples;
  p.t_ = s.t;
  p.x_ = s.v;
  const std::size_t n = s.t.size();
  p.v_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? i : i + 1;
    p.v_[i] = (p.x_[b] - p.x_[a]) / (p.t_[b] - p.t_[a]);
  }
  const auto [lo, hi] = std::minmax_element(p.x_.begin(), p.x_.end());
  p.stroke_ = *hi - *lo;
  char buf[160];
  std::snprintf(buf, sizeof buf, "piston from %zu samples over %.4g s, stroke %.4g m: ", n,
                s.duration(), p.stroke_);
  p.description_ = buf + s.origin;
  return p;
}

namespace {
// Linear interpolation of y over increasing t, held at the ends.
double linear(const std::vector<double>& t, const std::vector<double>& y, double at) {
  if (at <= t.front()) return y.front();
  if (at >= t.back()) return y.back();
  const auto j = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), at) - t.begin());
  const double a = (at - t[j - 1]) / (t[j] - t[j - 1]);
  return y[j - 1] + a * (y[j] - y[j - 1]);
}
}  // namespace

double PistonSignal::displacement(double t) const {
  if (kind_ == Kind::samples) return linear(t_, x_, t);
  return ramp_(t) * (0.5 * stroke_ * std::sin(omega_ * t) + a2_ * std::sin(2.0 * omega_ * t));
}

double PistonSignal::velocity(double t) const {
  if (kind_ == Kind::samples) {
    if (t <= t_.front() || t >= t_.back()) return 0.0;
    return linear(t_, v_, t);
  }
  const double x = 0.5 * stroke_ * std::sin(omega_ * t) + a2_ * std::sin(2.0 * omega_ * t);
  const double dx = omega_ * (0.5 * stroke_ * std::cos(omega_ * t) +
                              2.0 * a2_ * std::cos(2.0 * omega_ * t));
  double dr = 0.0;
  if (ramp_.active(t) && t > ramp_.t0) {
    dr = 0.5 * std::numbers::pi / ramp_.duration *
         std::sin(std::numbers::pi * (t - ramp_.t0) / ramp_.duration);
  }
  return ramp_(t) * dx + dr * x;
}

}  // namespace wavebroker::waves
