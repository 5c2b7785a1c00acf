#include "sph_client/sph/integrators.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

namespace wavebroker::sph {
namespace {

bool moves(ParticleKind k) { return k == ParticleKind::fluid; }

// Open-boundary buffer particles (open_boundary.hpp): advected by their own, imposed velocity;
// velocity and density are set between steps, not integrated.
bool advected(ParticleKind k) { return is_buffer(k); }

[[maybe_unused]] bool valid_dt(double dt) { return dt > 0.0 && std::isfinite(dt); }

// Evaluates the rates of P into r: resized, zeroed, filled by the functor.
template <int D>
void evaluate(const RatesFunction<D>& fn, const Particles<D>& P, Rates<D>& r) {
  r.resize(P.size());
  fn(P, r);
  assert(r.acc.size() == P.size() && r.drho.size() == P.size());
}

// Per-particle updates (the loops that run them are in the step functions).

// Verlet position of a moving particle: x^{n+1} = x^n + dt v^n + dt^2/2 a^n.
template <int D>
Vec<D> verlet_position(const Vec<D>& x, const Vec<D>& v, const Vec<D>& a, double dt) {
  return x + dt * v + (0.5 * dt * dt) * a;
}

// Leapfrog (q^{n-1} + 2 dt r^n) or Euler (q^n + dt r^n) update of a velocity or a density.
template <class Q>
Q verlet_update(const Q& q, const Q& q_prev, const Q& rate, double dt, bool euler) {
  return euler ? Q(q + dt * rate) : Q(q_prev + (2.0 * dt) * rate);
}

// DualSPHysics' density corrector: rho^n (2 - eps)/(2 + eps), eps = -(D/rho)^{n+1/2} dt.
double symplectic_density(double rho_n, double rho_half, double drho_half, double dt) {
  const double eps = -(drho_half / rho_half) * dt;
  assert(eps > -2.0 && eps < 2.0);
  return rho_n * (2.0 - eps) / (2.0 + eps);
}

}  // namespace

template <int D>
double max_acceleration(const Particles<D>& P, const Rates<D>& r) {
  assert(r.acc.size() == P.size());
  double a2 = 0.0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (moves(P.kind[i])) a2 = std::max(a2, r.acc[i].squaredNorm());
  }
  return std::sqrt(a2);
}

// ---- Verlet ----------------------------------------------------------------------------------

template <int D>
VerletIntegrator<D>::VerletIntegrator(RatesFunction<D> rates, int euler_every)
    : rates_fn_(std::move(rates)), euler_every_(euler_every) {
  assert(rates_fn_ && euler_every_ >= 0);
}

template <int D>
void VerletIntegrator<D>::step(Particles<D>& P, double dt) {
  step(P, [dt](const Rates<D>&) { return dt; });
}

template <int D>
double VerletIntegrator<D>::step(Particles<D>& P, const DtChooser<D>& choose_dt) {
  const std::size_t n = P.size();
  evaluate(rates_fn_, P, rates_);
  ++evaluations_;
  const double dt = choose_dt(rates_);
  assert(valid_dt(dt));

  // Euler on a start (no n-1 state) and when euler_every steps have passed since the last one.
  const bool euler = steps_since_euler_ < 0 ||
                     (euler_every_ > 0 && steps_since_euler_ + 1 >= euler_every_);
  assert(euler || (vel_prev_.size() == n && rho_prev_.size() == n));
  vel_prev_.resize(n);
  rho_prev_.resize(n);

  for (std::size_t i = 0; i < n; ++i) {
    const double rho_n = P.rho[i];
    const Vec<D> v_n = P.vel[i];
    if (advected(P.kind[i])) {
      P.pos[i] += dt * v_n;
    } else {
      P.rho[i] = verlet_update(rho_n, rho_prev_[i], rates_.drho[i], dt, euler);
      if (moves(P.kind[i])) {
        P.pos[i] = verlet_position(P.pos[i], v_n, rates_.acc[i], dt);
        P.vel[i] = verlet_update(v_n, vel_prev_[i], rates_.acc[i], dt, euler);
      }
    }
    rho_prev_[i] = rho_n;
    vel_prev_[i] = v_n;
  }
  if (hook_) hook_(P, rates_, euler ? MotionStage::verlet_euler : MotionStage::verlet_leapfrog, dt);
  steps_since_euler_ = euler ? 0 : steps_since_euler_ + 1;
  ++steps_;
  return dt;
}

// ---- Symplectic ------------------------------------------------------------------------------

template <int D>
SymplecticIntegrator<D>::SymplecticIntegrator(RatesFunction<D> rates)
    : rates_fn_(std::move(rates)) {
  assert(rates_fn_);
}

template <int D>
void SymplecticIntegrator<D>::step(Particles<D>& P, double dt) {
  step(P, [dt](const Rates<D>&) { return dt; });
}

template <int D>
double SymplecticIntegrator<D>::step(Particles<D>& P, const DtChooser<D>& choose_dt) {
  const std::size_t n = P.size();
  evaluate(rates_fn_, P, rates_n_);
  ++evaluations_;
  const double dt = choose_dt(rates_n_);
  assert(valid_dt(dt));
  const double half = 0.5 * dt;

  // Predictor: P becomes the state at n+1/2; the state at n is kept.
  pos_n_.resize(n);
  vel_n_.resize(n);
  rho_n_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    pos_n_[i] = P.pos[i];
    vel_n_[i] = P.vel[i];
    rho_n_[i] = P.rho[i];
    if (advected(P.kind[i])) {
      P.pos[i] += half * P.vel[i];
      continue;
    }
    P.rho[i] += half * rates_n_.drho[i];
    if (moves(P.kind[i])) {
      P.pos[i] += half * P.vel[i];
      P.vel[i] += half * rates_n_.acc[i];
    }
  }
  if (hook_) hook_(P, rates_n_, MotionStage::symplectic_predictor, dt);

  evaluate(rates_fn_, P, rates_half_);
  ++evaluations_;

  // Corrector: from the state at n with the rates at n+1/2.
  for (std::size_t i = 0; i < n; ++i) {
    if (advected(P.kind[i])) {
      P.pos[i] = pos_n_[i] + dt * vel_n_[i];
      continue;
    }
    P.rho[i] = symplectic_density(rho_n_[i], P.rho[i], rates_half_.drho[i], dt);
    if (moves(P.kind[i])) {
      const Vec<D> v_new = vel_n_[i] + dt * rates_half_.acc[i];
      P.pos[i] = pos_n_[i] + half * (vel_n_[i] + v_new);
      P.vel[i] = v_new;
    }
  }
  if (hook_) hook_(P, rates_half_, MotionStage::symplectic_corrector, dt);
  ++steps_;
  return dt;
}

template double max_acceleration<2>(const Particles<2>&, const Rates<2>&);
template double max_acceleration<3>(const Particles<3>&, const Rates<3>&);
template class VerletIntegrator<2>;
template class VerletIntegrator<3>;
template class SymplecticIntegrator<2>;
template class SymplecticIntegrator<3>;

}  // namespace wavebroker::sph
