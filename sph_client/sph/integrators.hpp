#pragma once
// Time integration of the momentum equation (paper eq. 5) and the continuity equation (paper
// eq. 7): the two explicit schemes of paper section 2.2, as DualSPHysics writes them
// (shared/notes/dualsphysics.md section 2). The physics enters only through a rates functor,
// so both schemes are tested without any SPH (tests/sph/test_integrators.cpp).
//
// Call order (either scheme):
//
//   VerletIntegrator<2> verlet(rates_fn);           // or SymplecticIntegrator<2> sym(rates_fn);
//   verlet.step(P, dt);                             // fixed dt [s], or, with a variable dt:
//   verlet.step(P, [&](const Rates<2>& r) {         // called once per step with the rates at the
//     return criteria.dt(h, c_max, max_acceleration(P, r), r.max_visc);   // start of the step
//   });
//   // after reordering, adding or removing particles: verlet.restart() (next step is Euler)
//
// The rates functor gets the state and a Rates resized to P.size() and zeroed; it fills acc
// [m/s^2] (gravity included), drho [kg/(m^3 s)] and max_visc [1/s] for every particle. It sees
// P as const: P.p is not touched here, so the functor derives the pressure from P.rho itself.
//
// Motion hook (set_motion_hook): boundary particles whose motion is not integrated here, the
// rigid bodies (rigid_body.hpp), are moved by a hook the scheme calls after each of its own
// updates, with the rates that update used: Symplectic after the predictor (rates at n, the
// particles now at n+1/2) and after the corrector (rates at n+1/2); Verlet after its step (rates
// at n; MotionStage says whether it was an Euler step). The hook may change positions,
// velocities and ghost offsets of the particles it owns, never the particle count.
//
// Particles: only ParticleKind::fluid particles move by the forces (position and velocity).
// Open-boundary buffer particles (ParticleKind::inlet, outlet; open_boundary.hpp) move with their
// own velocity, x^{n+1} = x^n + dt v^n (the imposed one; Symplectic: x^{n+1/2} = x^n + dt/2 v^n
// in the predictor), and keep their velocity and density: both are set between steps by the
// open boundaries, not integrated (DualSPHysics restores them the same way). Every other kind
// (walls, and body particles unless a motion hook moves them) keeps its position and velocity,
// and its density integrates like a fluid particle's (dynamic boundary particles,
// DualSPHysics' DBC). DualSPHysics also floors wall densities at rho0; that belongs to the
// boundary treatment and is not done here.
//
// Verlet (Verlet 1967; DualSPHysics JSphCpu.cpp:1523,1638 per the note), a = dv/dt, D = drho/dt
// at step n:
//
//   x^{n+1}   = x^n + dt v^n + dt^2/2 a^n
//   v^{n+1}   = v^{n-1} + 2 dt a^n,        rho^{n+1} = rho^{n-1} + 2 dt D^n     (leapfrog steps)
//   v^{n+1}   = v^n + dt a^n,              rho^{n+1} = rho^n + dt D^n           (Euler steps)
//
// An Euler step is taken on the first step after construction or restart() (there is no n-1
// state yet) and then on every euler_every-th step (DualSPHysics' VerletSteps = 40), which ties
// the odd and even leapfrog sequences back together. One rate evaluation per step. The leapfrog
// form assumes dt^n = dt^{n-1}; with a variable dt it is used as is, as DualSPHysics does.
// Second order in the state with or without the Euler steps, but its energy grows linearly in
// time on an undamped oscillator, where the Symplectic scheme's stays bounded (tests; SPH-9).
//
// Symplectic (position Verlet predictor-corrector; DualSPHysics JSphCpuSingle.cpp:897 and
// JSphCpu.cpp:1690+ per the note), rates at n, then at n+1/2:
//
//   predictor  x^{n+1/2}   = x^n + dt/2 v^n,   v^{n+1/2} = v^n + dt/2 a^n,
//              rho^{n+1/2} = rho^n + dt/2 D^n
//   corrector  v^{n+1}   = v^n + dt a^{n+1/2}
//              x^{n+1}   = x^n + dt (v^n + v^{n+1}) / 2
//              rho^{n+1} = rho^n (2 - eps) / (2 + eps),   eps = -(D/rho)^{n+1/2} dt
//
// The density corrector is DualSPHysics' form: for D = k rho it is the (1,1) Pade approximant of
// rho^n exp(k dt), so second order and positive for |k dt| < 2. For forces that do not depend on
// the velocity, x^{n+1} = x^{n+1/2} + dt/2 v^{n+1}: the scheme is the symplectic, time-reversible
// drift-kick-drift (paper ref. [34]). Two rate evaluations per step.

#include <cstddef>
#include <functional>
#include <vector>

#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/vec.hpp"

namespace wavebroker::sph {

/// Fills the rates of the state P (see the call order above).
template <int D>
using RatesFunction = std::function<void(const Particles<D>&, Rates<D>&)>;

/// Which update of a time step a motion hook follows (see the header).
enum class MotionStage { symplectic_predictor, symplectic_corrector, verlet_leapfrog, verlet_euler };

/// Moves the particles the integrator does not (see the header): hook(P, rates, stage, dt).
template <int D>
using MotionHook = std::function<void(Particles<D>&, const Rates<D>&, MotionStage, double)>;

/// Chooses the step dt [s] (> 0) from the rates at the start of the step.
template <int D>
using DtChooser = std::function<double(const Rates<D>&)>;

/// max_a |acc_a| [m/s^2] over the fluid particles (the ones that move), 0 if there are none:
/// |f|_max of the force criterion in time_step.hpp.
template <int D>
double max_acceleration(const Particles<D>& P, const Rates<D>& r);

template <int D>
class VerletIntegrator {
 public:
  /// euler_every >= 1: an Euler step every euler_every steps (DualSPHysics: 40); 0: Euler only
  /// on the first step (for tests of the bare leapfrog).
  explicit VerletIntegrator(RatesFunction<D> rates, int euler_every = 40);

  /// One step of dt [s] > 0 from the state in P to the next; P keeps its size.
  void step(Particles<D>& P, double dt);
  /// One step whose dt is choose_dt(rates at n); returns that dt [s].
  double step(Particles<D>& P, const DtChooser<D>& choose_dt);

  /// Drops the n-1 state: the next step is an Euler step. Needed after any change of the particle
  /// order or count (the n-1 state is stored by index).
  void restart() { steps_since_euler_ = -1; }
  /// Called after every step (see the header); empty: none.
  void set_motion_hook(MotionHook<D> hook) { hook_ = std::move(hook); }

  std::size_t rate_evaluations() const { return evaluations_; }
  std::size_t steps() const { return steps_; }
  /// The rates of the last evaluation (at the start of the last step).
  const Rates<D>& rates() const { return rates_; }
  int euler_every() const { return euler_every_; }

 private:
  RatesFunction<D> rates_fn_;
  MotionHook<D> hook_;
  int euler_every_;
  int steps_since_euler_ = -1;  ///< -1: no n-1 state
  std::size_t evaluations_ = 0;
  std::size_t steps_ = 0;
  Rates<D> rates_;
  std::vector<Vec<D>> vel_prev_;  ///< v^{n-1} [m/s]
  std::vector<double> rho_prev_;  ///< rho^{n-1} [kg/m^3]
};

template <int D>
class SymplecticIntegrator {
 public:
  explicit SymplecticIntegrator(RatesFunction<D> rates);

  /// One step of dt [s] > 0 (predictor, rates at n+1/2, corrector); P keeps its size.
  void step(Particles<D>& P, double dt);
  /// One step whose dt is choose_dt(rates at n); returns that dt [s]. (DualSPHysics instead
  /// takes the next dt as the smaller of the dts of the predictor and corrector rates of the
  /// previous step; rates() gives the corrector's rates for a caller that wants that.)
  double step(Particles<D>& P, const DtChooser<D>& choose_dt);
  /// Called after the predictor and after the corrector (see the header); empty: none.
  void set_motion_hook(MotionHook<D> hook) { hook_ = std::move(hook); }

  std::size_t rate_evaluations() const { return evaluations_; }
  std::size_t steps() const { return steps_; }
  /// The rates of the last evaluation (at n+1/2 of the last step).
  const Rates<D>& rates() const { return rates_half_; }

 private:
  RatesFunction<D> rates_fn_;
  MotionHook<D> hook_;
  std::size_t evaluations_ = 0;
  std::size_t steps_ = 0;
  Rates<D> rates_n_;     ///< rates at n
  Rates<D> rates_half_;  ///< rates at n+1/2
  std::vector<Vec<D>> pos_n_;  ///< x^n [m]
  std::vector<Vec<D>> vel_n_;  ///< v^n [m/s]
  std::vector<double> rho_n_;  ///< rho^n [kg/m^3]
};

extern template double max_acceleration<2>(const Particles<2>&, const Rates<2>&);
extern template double max_acceleration<3>(const Particles<3>&, const Rates<3>&);
extern template class VerletIntegrator<2>;
extern template class VerletIntegrator<3>;
extern template class SymplecticIntegrator<2>;
extern template class SymplecticIntegrator<3>;

}  // namespace wavebroker::sph
