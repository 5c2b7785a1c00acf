#pragma once
// The SPH solver loop: one variable time step of the weakly compressible SPH equations (paper
// eqs. 5-9) with dynamic boundary particles, assembled from the core pieces:
//
//   per rate evaluation (twice per Symplectic step, once per Verlet step), on the stage's state:
//     cells.build(x)                         CellList<D>, cell size 2h, over the domain box
//     wall densities from the fluid          optional (wall_correction.enabled): paper
//                                            section 3.2, correct_wall_densities
//     p_a = p(rho_a)                         update_pressure, eq. (8)
//     acc, drho, max_visc                    compute_rates, eqs. (5)-(7), (9); with the wall
//                                            correction the corrected walls' drho is zeroed
//   per step:
//     dt = CFL min(sqrt(h/|a|max), h/(c_max + h max_visc)),  c_max = max(c0, 10 |v|max)
//                                            TimeStepCriteria (DualSPHysics' form)
//     integrator step                        SymplecticIntegrator (default) or VerletIntegrator;
//                                            rigid bodies (rigid_body.hpp) moved after each of
//                                            its updates, from the fluid's force on them
//     particle shifting                      optional (shifting.coefficient > 0): fluid moved
//                                            down the concentration gradient of the step's
//                                            last rate evaluation (particle_shifting.hpp)
//     damping zones                          optional, fluid velocity reduced (damping_zone.hpp)
//     wall densities floored at rho0         optional, DualSPHysics' ComputeVelrhoBound
//     health check                           counts fluid particles out of the domain box or
//                                            with a non-finite / out-of-range density
//     every reorder_every steps: particle arrays permuted into cell order (memory locality);
//                                            Verlet restarted (its n-1 state is by index)
//
// Call order:
//
//   Solver<2> solver(std::move(particles), config);   // throws InputError on a bad config
//   while (solver.time() < t_end) solver.step();       // returns the dt taken [s]
//   solver.health(); solver.kinetic_energy(); solver.pressure_at(x);
//
// Between steps, edit_particles lets a caller change the particles (the open boundaries convert,
// create and remove buffer particles after every step; open_boundary.hpp).
//
// Particles that leave. A fluid particle outside the domain box (or at a non-finite position)
// after a step is removed and counted (Health::excluded, excluded_mass), as DualSPHysics
// excludes OUTPOS particles (shared/notes/dualsphysics.md section 2), but never silently: the
// count is in health() and the runner logs it. Keeping such particles is worse than removing
// them: one that spills over a wall falls freely outside the domain, its speed grows without
// bound, and with it the sound-speed bound 10 |v|max of the time step (SPH-12).
// exclude_out_of_domain = false keeps them (counted in left_domain). A particle with a bad density is counted, not removed.
//
// Pressure inside the rates functor. The integrators hand the functor a const Particles&, and
// compute_rates reads P.p, so p must be updated on that state first. Both integrators evaluate
// the rates on the Solver's own Particles object (they step it in place) and never read P.p, so
// the functor writes p into its own (non-const) member when the state it is given is that
// object: no copy at all. For any other state it copies the state into a
// scratch Particles once per evaluation and works on the copy.

#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "sph_client/sph/cell_list.hpp"
#include "sph_client/sph/damping_zone.hpp"
#include "sph_client/sph/integrators.hpp"
#include "sph_client/sph/interaction.hpp"
#include "sph_client/sph/particle_shifting.hpp"
#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/rigid_body.hpp"
#include "sph_client/sph/time_step.hpp"
#include "sph_client/sph/vec.hpp"
#include "sph_client/sph/wall_correction.hpp"

namespace wavebroker::sph {

template <int D>
struct SolverConfig {
  enum class Scheme { symplectic, verlet };

  InteractionParams<D> interaction;  ///< eos (c0 set), h, viscosity, delta-SPH, gravity
  TimeStepCriteria time_step;        ///< CFL = 0.2 by default
  Scheme scheme = Scheme::symplectic;
  int verlet_euler_every = 40;       ///< DualSPHysics' VerletSteps
  Vec<D> domain_lower = Vec<D>::Zero();  ///< the domain box [m]: cell-list grid and health check;
  Vec<D> domain_upper = Vec<D>::Zero();  ///< must contain every particle at the start
  std::size_t reorder_every = 100;   ///< steps between reorderings into cell order, 0 = never
  double max_density_deviation = 0.5;  ///< |rho/rho0 - 1| above this counts as bad_density [-]
  bool exclude_out_of_domain = true;   ///< remove (and count) fluid that leaves the domain box
  /// Wall pressure correction (paper section 3.2, mDBC); off by default (plain DBC).
  WallCorrectionParams wall_correction;
  /// Time-step collapse (see Solver::step): the CFL step is 0.2 h/c0 at rest and DualSPHysics
  /// floors it at 0.05 h/c0; 0.002 h/c0 is 100x below the usual step. 0 = never abort.
  double collapse_fraction = 0.002;
  std::size_t collapse_steps = 200;
  /// Passive damping zones (damping_zone.hpp), applied to the fluid after every step.
  std::vector<DampingZone> damping;
  /// Particle shifting after every step (particle_shifting.hpp); off by default.
  ShiftingParams shifting;
};

/// Fluid particles in trouble after the last step (they are kept, not removed).
struct Health {
  std::size_t left_domain = 0;  ///< outside the domain box, or at a non-finite position (kept)
  std::size_t bad_density = 0;  ///< rho non-finite or |rho/rho0 - 1| > max_density_deviation
  std::size_t excluded = 0;     ///< removed so far for leaving the domain box (cumulative)
  bool ok() const { return left_domain == 0 && bad_density == 0 && excluded == 0; }
};

template <int D>
class Solver {
 public:
  /// Takes the initial particles, and the rigid bodies made of some of them (built on these
  /// particles: RigidBodies::add). Throws InputError when the configuration is out of range
  /// (h, c0, time step criteria, domain box, max_density_deviation) or a particle lies outside
  /// the domain box.
  Solver(Particles<D> particles, const SolverConfig<D>& config, RigidBodies<D> bodies = {});
  // The integrator's rates functor points at this object.
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  /// Advances one variable time step of at most dt_limit [s] > 0 (the coupling ends its
  /// sub-steps exactly at the next coupling time that way); returns its dt [s]. Throws
  /// std::runtime_error when the time step has collapsed: collapse_steps steps in a row shorter
  /// than collapse_fraction h/c0 (not counting steps cut by dt_limit), which a run does not
  /// recover from (particles about to pass through each other, a blow-up) and would otherwise
  /// crawl on for hours.
  double step(double dt_limit = std::numeric_limits<double>::infinity());

  /// Changes the particles between steps (open boundaries, open_boundary.hpp: kinds, values,
  /// count): edit(P, time()) returns true when it added, removed or reordered particles. Then the
  /// Verlet n-1 state (by index) is dropped, the next step being an Euler step, as after
  /// reorder(); the Symplectic scheme and the cell list size themselves at every step. The
  /// pressure follows the edited densities and the health is checked again.
  using ParticleEdit = std::function<bool(Particles<D>&, double t)>;
  void edit_particles(const ParticleEdit& edit);

  /// The particles. Their p is that of the last rate evaluation (for Symplectic the state at
  /// n+1/2 of the last step), not of the current rho: use pressure_at or eos.pressure(rho).
  const Particles<D>& particles() const { return P_; }
  const SolverConfig<D>& config() const { return config_; }
  /// The rigid bodies: their motion and the fluid's force on them after the last step.
  const RigidBodies<D>& bodies() const { return bodies_; }
  /// Simulated time [s] and steps taken.
  double time() const { return time_; }
  std::size_t steps() const { return steps_; }
  /// dt of the last step [s] (0 before the first).
  double last_dt() const { return last_dt_; }
  /// Health of the fluid after the last step (also checked at construction).
  const Health& health() const { return health_; }
  /// Largest counts seen after any step so far.
  const Health& worst_health() const { return worst_; }
  /// Mass of the fluid particles removed for leaving the domain [kg] (per metre in 2-D).
  double excluded_mass() const { return excluded_mass_; }
  /// Where the last fluid particle removed for leaving the domain was (zero before any).
  const Vec<D>& last_excluded_at() const { return last_excluded_at_; }
  /// Rate evaluations so far (2 per Symplectic step, 1 per Verlet step).
  std::size_t rate_evaluations() const;
  /// Counts of the wall correction at the last rate evaluation (all zero when it is off).
  const WallCorrectionStats& wall_correction_stats() const { return wall_stats_; }
  /// Particles shifted, and left alone at the free surface, over all steps so far; the largest
  /// single shift [m] (all zero when shifting is off).
  const ShiftingStats& shifting_totals() const { return shifting_totals_; }

  /// sum over fluid particles of m |v|^2 / 2 [J] (per metre of span in 2-D).
  double kinetic_energy() const;

  /// Shepard-interpolated pressure at x [Pa]:
  ///   p(x) = sum_b p_b W(x - x_b) V_b / sum_b W(x - x_b) V_b,  V_b = m_b/rho_b,  b fluid,
  /// with p_b = p(rho_b) from the current densities (eq. 8). NaN when no fluid particle is
  /// within 2h of x. A brute-force loop over the particles: O(N), meant for gauges.
  double pressure_at(const Vec<D>& x) const;

 private:
  void evaluate_rates(const Particles<D>& state, Rates<D>& out);
  double choose_dt(const Rates<D>& r) const;
  void after_step();
  void exclude_lost_fluid();
  Health check_health() const;
  void reorder();

  SolverConfig<D> config_;
  Particles<D> P_;
  RigidBodies<D> bodies_;
  Particles<D> scratch_;  // only for rate evaluations on a state other than P_
  CellList<D> cells_;
  std::unique_ptr<SymplecticIntegrator<D>> symplectic_;
  std::unique_ptr<VerletIntegrator<D>> verlet_;
  double time_ = 0.0;
  double last_dt_ = 0.0;
  std::size_t steps_ = 0;
  std::size_t short_steps_ = 0;  // consecutive steps under collapse_fraction h/c0
  Health health_;
  Health worst_;
  std::size_t excluded_ = 0;      // fluid particles removed for leaving the domain
  double excluded_mass_ = 0.0;    // their mass [kg]
  Vec<D> last_excluded_at_ = Vec<D>::Zero();  // position of the last one [m]
  WallCorrectionStats wall_stats_;
  ShiftingStats shifting_totals_;
  std::vector<Vec<D>> grad_c_;  ///< of the last rate evaluation (shifting only)
  std::vector<double> div_r_;
};

extern template class Solver<2>;
extern template class Solver<3>;

}  // namespace wavebroker::sph
