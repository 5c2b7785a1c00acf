#pragma once
// The physics of a case file: "preset", "smoothing", "physics" and "time", read into the
// solver's configuration. A key a case leaves out takes its preset's value:
//
//   key                          "default" (the validated method)   "paper" (the paper's Table 2)
//   smoothing h                  2 dp                               2 dp
//   physics.viscosity_alpha      0.005                              0.01
//   physics.visco_bound_factor   0                                  1
//   physics.delta_sph            0.1                                0.1
//   physics.delta_sph_form       fourtakas                          molteni_colagrossi
//   physics.shifting             2                                  0 (off)
//   time.scheme                  symplectic                         verlet
//
// and in both: coefsound 20, CFL 0.2, rho0 1000, gamma 7, g 9.81, plain DBC walls, the wall
// correction (paper section 3.2) on the bodies' particles. Why each default: docs/decisions.md.

#include <string>

#include "common/json_fields.hpp"
#include "sph_client/sph/interaction.hpp"
#include "sph_client/sph/solver.hpp"

namespace wavebroker::sph {

struct PhysicsPreset {
  const char* name;
  double h_over_dp;           ///< [-]
  double viscosity_alpha;     ///< Monaghan alpha, eq. (6) [-]
  double visco_bound_factor;  ///< alpha factor of fluid-wall and fluid-body pairs [-]
  double delta_sph;           ///< delta of eq. (9) [-]
  DeltaSph::Form delta_sph_form;
  double shifting;            ///< particle shifting coefficient A [-], 0 = off
  SolverConfig<2>::Scheme scheme;
};

/// The preset named by the case's "preset" key ("default" without one); throws InputError
/// naming the key and the presets for any other name.
const PhysicsPreset& physics_preset(const JsonFields& root);

/// What the physics of a case needs from the rest of it.
struct PhysicsInput {
  double dp = 0.0;             ///< [m]
  double fluid_height = 0.0;   ///< vertical extent of the fluid regions [m] (default h_swl)
};

/// What read_physics gives besides the solver configuration.
struct PhysicsInfo {
  double h_over_dp = 0.0;
  double h_swl = 0.0;              ///< depth behind c0 = coefsound sqrt(g h_swl) [m]
  double expected_velocity = 0.0;  ///< [m/s]
  double t_end = 0.0;              ///< time.t_end [s]
  std::vector<std::string> warnings;
};

/// The physics a case runs with, every value resolved (defaults filled in): what the run log
/// prints and what the tests compare. Keys as in the case file.
nlohmann::json resolved_physics(const SolverConfig<2>& solver);

/// Reads "smoothing", "physics" and "time" of the case at root into solver (interaction, time
/// step, scheme, shifting, density checks). Throws InputError naming the key.
PhysicsInfo read_physics(const JsonFields& root, const PhysicsPreset& preset,
                         const PhysicsInput& in, SolverConfig<2>& solver);

}  // namespace wavebroker::sph
