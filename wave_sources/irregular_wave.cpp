#include "wave_sources/irregular_wave.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

#include "common/format.hpp"
#include "wave_sources/spec_keys.hpp"
#include "wave_theory/dispersion.hpp"

namespace wavebroker::waves {
namespace {

/// Exponent beyond which a component's vertical factor is negligible: e^-40 ~ 4e-18.
constexpr double kNegligible = 40.0;

/// Steps the first `active` components one level down (cP_i *= step_p_i, cQ_i *= step_q_i) and
/// returns sum_i (cP_i + cQ_i). Two partial sums break the floating-add latency chain (the loop is
/// store-bound: more sums or interleaved P/Q storage do not pay).
double step_and_sum(double* cP, double* cQ, const double* step_p, const double* step_q,
                    std::size_t active) {
  double s0 = 0.0, s1 = 0.0;
  std::size_t i = 0;
  for (; i + 2 <= active; i += 2) {
    cP[i] *= step_p[i];
    cQ[i] *= step_q[i];
    cP[i + 1] *= step_p[i + 1];
    cQ[i + 1] *= step_q[i + 1];
    s0 += cP[i] + cQ[i];
    s1 += cP[i + 1] + cQ[i + 1];
  }
  if (i < active) {
    cP[i] *= step_p[i];
    cQ[i] *= step_q[i];
    s0 += cP[i] + cQ[i];
  }
  return s0 + s1;
}

/// sum_i (cP_i + cQ_i) without a step (a level at the surface).
double sum_state(const double* cP, const double* cQ, std::size_t active) {
  double sum = 0.0;
  for (std::size_t i = 0; i < active; ++i) sum += cP[i] + cQ[i];
  return sum;
}

/// Throws std::domain_error if a trough reaches the bed: the stretched coordinate needs d + eta > 0.
void require_water_column(double eta, double depth) {
  if (!(depth + eta > 0.0)) {
    throw std::domain_error("irregular: the trough eta = " + number_text(eta) +
                            " m reaches the bed; no water column to evaluate");
  }
}

}  // namespace

IrregularWave::IrregularWave(const IrregularWaveParams& p) : p_(p) {
  // Programmer errors: make_irregular rejects these with the key named.
  assert(p_.Hs > 0.0 && p_.Tp > 0.0 && p_.depth > 0.0 && p_.g > 0.0 && p_.components >= 1);
  assert(p_.direction == 1 || p_.direction == -1);
  if (p_.shape == SpectrumShape::pierson_moskowitz) p_.gamma = 1.0;
  assert(p_.gamma >= 1.0);
  f_min_ = p_.f_min.value_or(kDefaultFMinOverFp / p_.Tp);
  f_max_ = p_.f_max.value_or(kDefaultFMaxOverFp / p_.Tp);
  components_ = discretise(JonswapSpectrum{p_.Hs, p_.Tp, p_.gamma},
                           SpectrumDiscretisation{f_min_, f_max_, p_.components, p_.seed});
  const std::size_t n = components_.size();
  for (auto* v : {&k_, &sk_, &omega_, &phase_, &a_, &a_omega_, &p_top_, &q_top_, &q_bed_}) {
    v->resize(n);
  }
  const double d = p_.depth;
  for (std::size_t i = 0; i < n; ++i) {
    const WaveComponent& c = components_[i];
    k_[i] = solve_dispersion(c.omega, d, p_.g);
    sk_[i] = p_.direction * k_[i];
    omega_[i] = c.omega;
    phase_[i] = c.phase;
    a_[i] = c.amplitude;
    a_omega_[i] = c.amplitude * c.omega;
    const double kd = k_[i] * d;
    const double denominator = -std::expm1(-2.0 * kd);  // 1 - e^{-2kd}, accurate for small kd
    const double e = std::exp(-kd);
    p_top_[i] = 1.0 / denominator;
    q_top_[i] = e * e / denominator;
    q_bed_[i] = e / denominator;
    if (kd <= kNegligible) n_q_ = i + 1;
    // u_profile relies on ascending k (ascending omega: bins ascend, draws stay in their bin).
    assert(i == 0 || k_[i] >= k_[i - 1]);
  }
  ramp_ = Ramp{0.0, p_.ramp_time};
}

double IrregularWave::theta(std::size_t i, double x, double t) const {
  return sk_[i] * x - omega_[i] * t + phase_[i];
}

double IrregularWave::stretched(double z, double eta) const {
  const double d = p_.depth;
  require_water_column(eta, d);
  return std::min((z + d) * d / (d + eta), d);  // z~ = z' + d, z' = d (z - eta)/(d + eta)
}

double IrregularWave::discretised_Hs() const { return 4.0 * std::sqrt(zeroth_moment(components_)); }

double IrregularWave::eta(double x, double t) const {
  const double r = ramp_(t);
  if (r == 0.0) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < a_.size(); ++i) sum += a_[i] * std::cos(theta(i, x, t));
  return r * sum;
}

double IrregularWave::u(double x, double z, double t) const {
  const double surface = eta(x, t);
  require_in_water(z, surface, p_.depth, "irregular u");
  const double r = ramp_(t);
  if (r == 0.0) return 0.0;
  const double zs = stretched(z, surface);
  const double d = p_.depth;
  double sum = 0.0;
  for (std::size_t i = 0; i < a_.size(); ++i) {
    // cosh(k z~)/sinh(kd) = P + Q (header comment)
    const double profile =
        p_top_[i] * std::exp(k_[i] * (zs - d)) + q_bed_[i] * std::exp(-k_[i] * zs);
    sum += a_omega_[i] * profile * std::cos(theta(i, x, t));
  }
  return p_.direction * r * sum;
}

double IrregularWave::w(double x, double z, double t) const {
  const double surface = eta(x, t);
  require_in_water(z, surface, p_.depth, "irregular w");
  const double r = ramp_(t);
  if (r == 0.0) return 0.0;
  const double zs = stretched(z, surface);
  const double d = p_.depth;
  double sum = 0.0;
  for (std::size_t i = 0; i < a_.size(); ++i) {
    const double kd = k_[i] * d;
    // sinh(k z~)/sinh(kd): directly where it cannot overflow (and P - Q would cancel), else
    // P - Q, which never overflows.
    const double profile =
        kd < 1.0 ? std::sinh(k_[i] * zs) / std::sinh(kd)
                 : p_top_[i] * std::exp(k_[i] * (zs - d)) - q_bed_[i] * std::exp(-k_[i] * zs);
    sum += a_omega_[i] * profile * std::sin(theta(i, x, t));
  }
  return r * sum;
}

namespace {

// The indices of z from the highest level to the lowest (stable for equal levels).
std::vector<std::size_t> top_down(std::span<const double> z) {
  std::vector<std::size_t> order(z.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (std::is_sorted(z.begin(), z.end())) {
    std::reverse(order.begin(), order.end());
  } else if (!std::is_sorted(z.begin(), z.end(), std::greater<>())) {
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return z[a] > z[b]; });
  }
  return order;
}

}  // namespace

std::size_t IrregularWave::u_profile(double x, std::span<const double> z, double t,
                                     std::span<double> out) const {
  const std::size_t n = a_.size();
  const double d = p_.depth;
  const double r = ramp_(t);

  // State per component, once per (x, t): cP_i = c_i P_i and cQ_i = c_i Q_i at the surface
  // (z~ = d), with c_i = s r a_i omega_i cos(theta_i); u at a level is sum_i (cP_i + cQ_i).
  // cQ_i is kept 0 for i >= n_q_ (kd > 40, Q < e^-40), and so is its step factor.
  std::vector<double> scratch(4 * n);
  double* const cP = scratch.data();
  double* const cQ = cP + n;
  double* const step_p = cQ + n;      // e^{-k_i dz~}: P one step down
  double* const step_q = step_p + n;  // e^{+k_i dz~}: Q one step down
  double surface = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ct = std::cos(theta(i, x, t));
    surface += a_[i] * ct;
    const double c = p_.direction * r * a_omega_[i] * ct;
    cP[i] = c * p_top_[i];
    cQ[i] = i < n_q_ ? c * q_top_[i] : 0.0;
  }
  surface *= r;
  for (double zi : z) {
    if (zi < -d) require_in_water(zi, surface, d, "irregular u_profile");  // throws
  }
  require_water_column(surface, d);

  // Visit the levels from the top down (P then only shrinks, and a P that underflows is right).
  const std::vector<std::size_t> order = top_down(z);

  // A spacing within this relative tolerance of the last one reuses its step factors. The state's
  // height z_state then moves by the spacing actually applied, so the mismatch (round-off in a
  // uniform grid) never accumulates: each level is evaluated within 1e-9 dz~ of its own height.
  constexpr double kSameStep = 1e-9;
  double z_state = d;  // [m] z~ of the current state
  double step = -1.0;  // [m] dz~ that step_p, step_q belong to
  // Components are in ascending k. Those with k (d - z~) > kNegligible contribute below
  // e^-kNegligible ~ 4e-18 of their surface value here and deeper: they drop out (`active`).
  std::size_t active = n;
  double value = 0.0;
  bool have_value = false;
  std::size_t above = 0;
  const double scale = d / (d + surface);
  for (std::size_t j : order) {
    double zj = z[j];
    if (zj > surface) {
      zj = surface;
      ++above;
    }
    const double zs = std::min((zj + d) * scale, d);  // Wheeler: z~ = (z + d) d / (d + eta)
    const double delta = z_state - zs;
    if (have_value && !(delta > 0.0)) {  // the same height as the previous level
      out[j] = value;
      continue;
    }
    if (delta > 0.0) {
      const bool reuse = std::abs(delta - step) <= kSameStep * step;
      if (!reuse) step = delta;
      z_state -= step;
      while (active > 0 && k_[active - 1] * (d - z_state) > kNegligible) --active;
      if (!reuse) {
        for (std::size_t i = 0; i < active; ++i) {
          step_p[i] = std::exp(-k_[i] * step);
          // 1/e^{-k step} is finite: k step <= kd <= kNegligible for the components with a Q.
          step_q[i] = i < n_q_ ? 1.0 / step_p[i] : 0.0;
        }
      }
      value = step_and_sum(cP, cQ, step_p, step_q, active);
    } else {
      value = sum_state(cP, cQ, active);
    }
    have_value = true;
    out[j] = value;
  }
  return above;
}

nlohmann::json IrregularWave::describe() const {
  const double kp_d = solve_dispersion(2.0 * std::numbers::pi / p_.Tp, p_.depth, p_.g) * p_.depth;
  return {{"kind", "irregular"},
          {"spectrum", p_.shape == SpectrumShape::jonswap ? "jonswap" : "pm"},
          {"Hs", p_.Hs},
          {"Tp", p_.Tp},
          {"gamma", p_.gamma},
          {"components", components_.size()},
          {"seed", p_.seed},
          {"f_min", f_min_},
          {"f_max", f_max_},
          {"Hs_m0", discretised_Hs()},
          {"frequencies", "random within equal bins (no repeat period)"},
          {"stretching", "wheeler"},
          {"depth", p_.depth},
          {"g", p_.g},
          {"direction", p_.direction},
          {"ramp_time", p_.ramp_time},
          {"kd_peak", kp_d}};
}

namespace {

/// A count or seed: JSON integer >= 0, whether parsed (unsigned) or built in C++ (signed int).
std::uint64_t non_negative_integer(const JsonFields& f, const char* key) {
  const auto& v = f.any(key);
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  if (v.is_number_integer() && v.get<std::int64_t>() >= 0) {
    return static_cast<std::uint64_t>(v.get<std::int64_t>());
  }
  f.fail(key, "expected a non-negative integer");
}

}  // namespace

WaveSourcePtr make_irregular(const JsonFields& f, double depth, double g) {
  f.only({"kind", "spectrum", "Hs", "Tp", "gamma", "components", "seed", "f_min", "f_max",
          "direction", "ramp_time", "depth"});
  IrregularWaveParams p;
  p.depth = depth;
  p.g = g;
  check_scene_depth(f, depth);
  const std::string shape = f.string_or("spectrum", "jonswap");
  if (shape == "jonswap") {
    p.shape = SpectrumShape::jonswap;
    p.gamma = f.number_or("gamma", 3.3);
    // A_gamma = 1 - 0.287 ln(gamma) keeps m0 within ~2 % of Hs^2/16 only for moderate gamma.
    if (!(p.gamma >= 1.0 && p.gamma <= 10.0)) {
      f.fail("gamma", "must be between 1 and 10, got " + number_text(p.gamma));
    }
  } else if (shape == "pm") {
    p.shape = SpectrumShape::pierson_moskowitz;
    if (f.has("gamma") && f.number("gamma") != 1.0) {
      f.fail("gamma", "must be absent or 1 for the Pierson-Moskowitz spectrum (use \"jonswap\")");
    }
    p.gamma = 1.0;
  } else {
    f.fail("spectrum", "unknown spectrum " + excerpt(shape) + " (expected \"jonswap\" or \"pm\")");
  }
  p.Hs = positive_key(f, "Hs");
  p.Tp = positive_key(f, "Tp");
  if (p.Hs > 0.78 * depth) {
    f.fail("Hs", "Hs/d = " + number_text(p.Hs / depth) +
                     " exceeds the depth-limited breaking criterion Hs/d <= 0.78");
  }
  if (f.has("components")) {
    const std::uint64_t n = non_negative_integer(f, "components");
    if (n < 16 || n > 4096) {
      f.fail("components", "must be between 16 and 4096, got " + std::to_string(n));
    }
    p.components = static_cast<std::size_t>(n);
  }
  if (f.has("seed")) p.seed = non_negative_integer(f, "seed");
  const double fp = 1.0 / p.Tp;
  const double f_min = f.has("f_min") ? positive_key(f, "f_min") : kDefaultFMinOverFp * fp;
  const double f_max = f.has("f_max") ? positive_key(f, "f_max") : kDefaultFMaxOverFp * fp;
  if (!(f_min < f_max)) {
    f.fail("f_min", "= " + number_text(f_min) + " Hz must be below f_max = " +
                        number_text(f_max) + " Hz");
  }
  if (!(f_min < fp)) {
    f.fail("f_min", "= " + number_text(f_min) + " Hz must be below the peak frequency 1/Tp = " +
                        number_text(fp) + " Hz");
  }
  if (f_max > 10.0 * fp) {  // beyond it the spectrum holds nothing and the band is wasted
    f.fail("f_max", "= " + number_text(f_max) + " Hz is above 10/Tp = " +
                        number_text(10.0 * fp) + " Hz, where the spectrum is negligible");
  }
  if (!(f_max > fp)) {
    f.fail("f_max", "= " + number_text(f_max) + " Hz must be above the peak frequency 1/Tp = " +
                        number_text(fp) + " Hz");
  }
  if (f.has("f_min")) p.f_min = f_min;
  if (f.has("f_max")) p.f_max = f_max;
  p.direction = direction_key(f);
  p.ramp_time = f.number_or("ramp_time", 0.0);
  if (p.ramp_time < 0.0) f.fail("ramp_time", "must not be negative");
  // Where the dispersion solver is tested and sinh(kd) stays far from overflow (as for airy).
  const double two_pi = 2.0 * std::numbers::pi;
  const double kd_peak = solve_dispersion(two_pi * fp, depth, g) * depth;
  if (!(kd_peak >= 1e-4 && kd_peak <= 200.0)) {
    f.fail("Tp", "gives kd = " + number_text(kd_peak) + " at the peak, outside the supported "
                 "range [1e-4, 200]");
  }
  const double kd_low = solve_dispersion(two_pi * f_min, depth, g) * depth;
  if (!(kd_low >= 1e-4)) {
    f.fail("f_min", "gives kd = " + number_text(kd_low) + " below the supported 1e-4");
  }
  return std::make_unique<IrregularWave>(p);
}

}  // namespace wavebroker::waves
