#include "sph_client/sph/solver.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "common/input_error.hpp"
#include "sph_client/sph/wendland_kernel.hpp"

namespace wavebroker::sph {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("solver." + what);
}

template <int D>
bool in_box(const Vec<D>& x, const Vec<D>& lo, const Vec<D>& hi) {
  for (int d = 0; d < D; ++d) {
    if (!(x[d] >= lo[d] && x[d] <= hi[d])) return false;  // false for NaN too
  }
  return true;
}

template <int D>
const SolverConfig<D>& validated(const SolverConfig<D>& c) {
  const auto& prm = c.interaction;
  require(prm.h > 0.0 && std::isfinite(prm.h), "interaction.h: expected a positive number [m]");
  require(prm.eos.c0 > 0.0 && std::isfinite(prm.eos.c0),
          "interaction.eos.c0: expected a positive number [m/s]");
  require(prm.eos.rho0 > 0.0 && prm.eos.gamma > 0.0,
          "interaction.eos: expected rho0 > 0 and gamma > 0");
  require(c.verlet_euler_every >= 0, "verlet_euler_every: expected >= 0");
  require(c.max_density_deviation > 0.0, "max_density_deviation: expected a positive number");
  require(c.collapse_fraction >= 0.0 && c.collapse_fraction < 1.0 && c.collapse_steps > 0,
          "collapse_fraction: expected 0 <= fraction < 1 and collapse_steps > 0");
  for (int d = 0; d < D; ++d) {
    require(std::isfinite(c.domain_lower[d]) && std::isfinite(c.domain_upper[d]) &&
                c.domain_upper[d] > c.domain_lower[d],
            "domain_upper: expected domain_upper > domain_lower along axis " +
                std::to_string(d));
  }
  c.time_step.validate();
  validate(c.shifting);
  return c;
}

// Shifting needs grad C and div r from the pair loop.
template <int D>
SolverConfig<D> with_concentration(SolverConfig<D> c) {
  c.interaction.concentration = c.interaction.concentration || c.shifting.enabled();
  return c;
}

}  // namespace

template <int D>
Solver<D>::Solver(Particles<D> particles, const SolverConfig<D>& config, RigidBodies<D> bodies)
    : config_(with_concentration(validated(config))),
      P_(std::move(particles)),
      bodies_(std::move(bodies)),
      cells_(2.0 * config_.interaction.h, config_.domain_lower, config_.domain_upper) {
  for (std::size_t i = 0; i < P_.size(); ++i) {
    require(in_box<D>(P_.pos[i], config_.domain_lower, config_.domain_upper),
            "domain: particle " + std::to_string(i) + " lies outside the domain box");
  }
  RatesFunction<D> fn = [this](const Particles<D>& s, Rates<D>& r) { evaluate_rates(s, r); };
  if (config_.scheme == SolverConfig<D>::Scheme::verlet) {
    verlet_ = std::make_unique<VerletIntegrator<D>>(std::move(fn), config_.verlet_euler_every);
  } else {
    symplectic_ = std::make_unique<SymplecticIntegrator<D>>(std::move(fn));
  }
  if (!bodies_.empty()) {
    bodies_.set_gravity(config_.interaction.gravity);
    MotionHook<D> hook = [this](Particles<D>& P, const Rates<D>& r, MotionStage stage,
                                double dt) { bodies_.update(P, r, stage, dt); };
    if (verlet_) {
      verlet_->set_motion_hook(std::move(hook));
    } else {
      symplectic_->set_motion_hook(std::move(hook));
    }
  }
  update_pressure(P_, config_.interaction.eos);
  health_ = check_health();
  worst_ = health_;
}

template <int D>
void Solver<D>::evaluate_rates(const Particles<D>& state, Rates<D>& out) {
  // See the header: the integrators step P_ in place and never read P.p, so writing P_.p is
  // safe and avoids copying the particles; any other state goes through scratch_.
  Particles<D>* target = &P_;
  if (&state != &P_) {
    scratch_ = state;
    target = &scratch_;
  }
  cells_.build(target->pos);
  const WallCorrectionParams& wc = config_.wall_correction;
  if (wc.enabled) wall_stats_ = correct_wall_densities(*target, cells_, config_.interaction, wc);
  update_pressure(*target, config_.interaction.eos);
  compute_rates(*target, cells_, config_.interaction, out);
  if (wc.enabled) zero_corrected_density_rates(*target, out.drho);
  if (config_.shifting.enabled()) {  // the last evaluation of a step is the one after_step uses
    // Swapped, not copied: the integrators never read these, and compute_rates resizes them.
    grad_c_.swap(out.grad_c);
    div_r_.swap(out.div_r);
  }
}

template <int D>
double Solver<D>::choose_dt(const Rates<D>& r) const {
  // Called by the integrator with the rates at the start of the step, when P_ is that state.
  double v2 = 0.0;
  for (std::size_t i = 0; i < P_.size(); ++i) {
    if (P_.kind[i] == ParticleKind::fluid) v2 = std::max(v2, P_.vel[i].squaredNorm());
  }
  const double c_max = std::max(config_.interaction.eos.c0, 10.0 * std::sqrt(v2));
  return config_.time_step.dt(config_.interaction.h, c_max, max_acceleration(P_, r), r.max_visc);
}

template <int D>
double Solver<D>::step(double dt_limit) {
  assert(dt_limit > 0.0);
  bool cut = false;
  const DtChooser<D> chooser = [this, dt_limit, &cut](const Rates<D>& r) {
    const double dt = choose_dt(r);
    cut = dt_limit < dt;
    return cut ? dt_limit : dt;
  };
  const double dt = verlet_ ? verlet_->step(P_, chooser) : symplectic_->step(P_, chooser);
  time_ += dt;
  last_dt_ = dt;
  ++steps_;
  after_step();
  const double floor = config_.collapse_fraction * config_.interaction.h / config_.interaction.eos.c0;
  short_steps_ = !cut && dt < floor ? short_steps_ + 1 : 0;
  if (config_.collapse_fraction > 0.0 && short_steps_ >= config_.collapse_steps) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "time step collapsed at t = %.6g s: %zu steps in a row shorter than %.3g s "
                  "(%.3g h/c0), the last %.3g s; the flow has blown up or particles are about to "
                  "pass through each other (look at the last VTK snapshot)",
                  time_, short_steps_, floor, config_.collapse_fraction, dt);
    throw std::runtime_error(buf);
  }
  return dt;
}

template <int D>
void Solver<D>::edit_particles(const ParticleEdit& edit) {
  if (edit(P_, time_) && verlet_) verlet_->restart();  // its n-1 state is by index
  update_pressure(P_, config_.interaction.eos);
  health_ = check_health();
  worst_.left_domain = std::max(worst_.left_domain, health_.left_domain);
  worst_.bad_density = std::max(worst_.bad_density, health_.bad_density);
}

template <int D>
void Solver<D>::after_step() {
  if (config_.shifting.enabled()) {
    const ShiftingStats s = apply_shifting(P_, grad_c_, div_r_, config_.interaction.h, last_dt_,
                                           config_.shifting);
    shifting_totals_.shifted += s.shifted;
    shifting_totals_.free_surface += s.free_surface;
    shifting_totals_.max_shift = std::max(shifting_totals_.max_shift, s.max_shift);
  }
  for (const DampingZone& z : config_.damping) z.apply(P_, last_dt_);
  // Wall and body densities floored at rho0 (DualSPHysics' ComputeVelrhoBound: a wall must not
  // pull fluid in); buffer particles get their density from the open boundaries.
  const double rho0 = config_.interaction.eos.rho0;
  for (std::size_t i = 0; i < P_.size(); ++i) {
    const bool wall = P_.kind[i] == ParticleKind::wall || P_.kind[i] == ParticleKind::body;
    if (wall && P_.rho[i] < rho0) P_.rho[i] = rho0;
  }
  if (config_.exclude_out_of_domain) exclude_lost_fluid();
  health_ = check_health();
  worst_.left_domain = std::max(worst_.left_domain, health_.left_domain);
  worst_.bad_density = std::max(worst_.bad_density, health_.bad_density);
  worst_.excluded = excluded_;
  if (config_.reorder_every > 0 && steps_ % config_.reorder_every == 0) reorder();
}

template <int D>
void Solver<D>::exclude_lost_fluid() {
  std::size_t kept = 0;
  const std::size_t n = P_.size();
  std::vector<std::uint8_t> keep(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (P_.kind[i] == ParticleKind::fluid &&
        !in_box<D>(P_.pos[i], config_.domain_lower, config_.domain_upper)) {
      keep[i] = 0;
      ++excluded_;
      excluded_mass_ += P_.mass[i];
      last_excluded_at_ = P_.pos[i];
    }
  }
  for (std::size_t i = 0; i < n; ++i) kept += keep[i];
  if (kept == n) return;
  P_.for_each_field([&keep](auto& field) {
    std::size_t out = 0;
    for (std::size_t i = 0; i < field.size(); ++i) {
      if (keep[i]) field[out++] = field[i];
    }
    field.resize(out);
  });
  if (verlet_) verlet_->restart();  // its n-1 state is by index
}

template <int D>
Health Solver<D>::check_health() const {
  Health h;
  h.excluded = excluded_;
  const double rho0 = config_.interaction.eos.rho0;
  for (std::size_t i = 0; i < P_.size(); ++i) {
    if (P_.kind[i] != ParticleKind::fluid) continue;
    if (!in_box<D>(P_.pos[i], config_.domain_lower, config_.domain_upper)) ++h.left_domain;
    const double dev = std::abs(P_.rho[i] / rho0 - 1.0);
    if (!(dev <= config_.max_density_deviation)) ++h.bad_density;  // NaN counts
  }
  return h;
}

template <int D>
void Solver<D>::reorder() {
  // The cell list was built on the last stage's positions; its order is a permutation that
  // groups the particles by cell well enough (they moved less than a cell since). The next
  // evaluation rebuilds it on the current positions anyway.
  cells_.build(P_.pos);
  const auto& order = cells_.order();
  P_.for_each_field([&order](auto& field) {
    std::remove_reference_t<decltype(field)> scratch;
    apply_order(order, field, scratch);
  });
  cells_.adopt_sorted_order();
  if (verlet_) verlet_->restart();
}

template <int D>
std::size_t Solver<D>::rate_evaluations() const {
  return verlet_ ? verlet_->rate_evaluations() : symplectic_->rate_evaluations();
}

template <int D>
double Solver<D>::kinetic_energy() const {
  double ke = 0.0;
  for (std::size_t i = 0; i < P_.size(); ++i) {
    if (P_.kind[i] == ParticleKind::fluid) ke += 0.5 * P_.mass[i] * P_.vel[i].squaredNorm();
  }
  return ke;
}

template <int D>
double Solver<D>::pressure_at(const Vec<D>& x) const {
  const WendlandKernel<D> kernel{config_.interaction.h};
  const double r2max = kernel.support() * kernel.support();
  double num = 0.0, den = 0.0;
  for (std::size_t b = 0; b < P_.size(); ++b) {
    if (P_.kind[b] != ParticleKind::fluid) continue;
    const double r2 = (x - P_.pos[b]).squaredNorm();
    if (!(r2 < r2max)) continue;
    const double wv = kernel.W(std::sqrt(r2)) * P_.mass[b] / P_.rho[b];
    num += config_.interaction.eos.pressure(P_.rho[b]) * wv;
    den += wv;
  }
  return den > 0.0 ? num / den : std::numeric_limits<double>::quiet_NaN();
}

template class Solver<2>;
template class Solver<3>;

}  // namespace wavebroker::sph
