#pragma once
// Wall pressure correction, paper section 3.2 "Fixed boundary condition with pressure
// correction" (DualSPHysics' mDBC, shared/notes/dualsphysics.md section 1; after Marrone et al.,
// paper ref. [40]): the dynamic boundary particles (DBC) are treated as an open-boundary buffer
// whose velocity is zero and whose density is extrapolated from the fluid through a ghost node.
// Plain DBC walls get their density from the continuity equation only; they then push the fluid
// away (the unphysical gap between wall and fluid the paper mentions) and carry noisy pressures.
//
// For every boundary particle b (kind != fluid) with a non-zero ghost offset (Particles::ghost):
//
//   x_g   = x_b + ghost_b                     ghost node, mirror image of x_b in the fluid
//   rho_g, grad rho_g                         GhostInterpolator::density at x_g (eqs. 10-13)
//   first_order:  rho_b = rho_g + grad rho_g . (x_b - x_g)                      paper eq. (14)
//   shepard:      rho_b = rho_g + rho0 g . (x_b - x_g) / c0^2     (hydrostatic_shift, default)
//                 rho_b = rho_g                                   (hydrostatic_shift = false)
//   none:         rho_b = rho0
//   then          rho_b = max(rho_b, rho0)                        (clamp_to_rho0, default on)
//
// So a hydrostatic fluid continues linearly into the wall: the wall particle at depth d gets the
// density of depth d, and the fluid next to the wall sees the pressure it would see in more
// fluid instead of a wall that has compressed until it balances the fluid's weight.
//
// Decisions (see the tests for the measured numbers):
// - Shepard fallback with the hydrostatic shift. The fallback is taken where the gradient is
//   unreliable, not where the physics changes; dp/drho = c0^2 near rho0 (eq. 8), so
//   rho0 g . (x_b - x_g) / c0^2 is the density difference of the hydrostatic pressure between
//   ghost and wall, the gradient a fluid at rest has. It is what mDBC2 adds to its Shepard
//   pressure (p_b = c0^2 (rho_g - rho0) + rho0 g . n (x_b - x_g)); without it a Shepard wall at
//   the bottom would be one ghost distance of hydrostatic head too light.
// - Clamp at rho0 by default, measured to be needed in dynamic flows. In the still tank it never
//   acts (the fluid is above rho0 next to every wall below the water). But where the fluid goes
//   into tension (an acoustic rarefaction after an impact), an unclamped wall mirrors the
//   tension, pulls the fluid in, and the run breaks up: in the tests' tank (exploratory runs, not
//   kept as tests: too long and chaotic for a fixed tolerance) with the fluid
//   dropped from 0.5 dp (dp = 0.02 m), fluid particles went through the bottom and out of the
//   domain at t = 1.3 s without the clamp, and the run stayed healthy for 2 s with it. In a
//   sloshing start (u = 0.2 m/s) the bottom-row pressure std was 2478 Pa unclamped, 68 Pa
//   clamped (plain DBC: 336 Pa). This is plain DBC's reason for its clamp (a wall must not
//   suck fluid in); DualSPHysics' mDBC2 clamps its thin-support Shepard case. Set false to
//   mirror the fluid's tension exactly.
// - Wall continuity. The correction replaces rho_b at every rate evaluation (every stage of the
//   time scheme), so the continuity equation's rate for b only moves the stored value away from
//   the extrapolated one between evaluations and is overwritten before it is used. The solver
//   therefore zeroes it (zero_corrected_density_rates): the stored wall density after a step is
//   then the last extrapolated value (meaningful output), and no spurious drift enters the
//   integrators (the Symplectic density corrector's |eps| < 2 assert, Verlet's n-1 state).
//   Boundary particles without a ghost offset keep their continuity equation (plain DBC).
// - Velocity. Walls are fixed here: v_b = 0 (the fill sets it; the integrators never move them),
//   and the artificial viscosity sees that. Hook for moving walls (not built): sample the fluid
//   velocity at the ghost node with GhostInterpolator::sample<D>(..., P.vel[j]) and set
//   v_b = 2 v_wall - v_g (no-slip) or v_b = v_g (free-slip), as mDBC2 does; the shift of the
//   density would then use g - a_wall in place of g.
//
// Call order, every rate evaluation (Solver::evaluate_rates):
//
//   cells.build(P.pos);
//   stats = correct_wall_densities(P, cells, prm, wc);   // rho of the corrected walls
//   update_pressure(P, prm.eos);                          // their p follows, eq. (8)
//   compute_rates(P, cells, prm, rates);
//   zero_corrected_density_rates(P, rates.drho);

#include <cstddef>
#include <vector>

#include "sph_client/sph/cell_list.hpp"
#include "sph_client/sph/ghost_interpolation.hpp"
#include "sph_client/sph/interaction.hpp"
#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/vec.hpp"

namespace wavebroker::sph {

struct WallCorrectionParams {
  bool enabled = false;  ///< off: plain DBC (the solver's default, existing behaviour)
  GhostInterpolationParams ghost;  ///< thresholds of the ghost-node interpolation
  bool hydrostatic_shift = true;   ///< add rho0 g . (x_b - x_g) / c0^2 to a Shepard value
  bool clamp_to_rho0 = true;       ///< rho_b >= rho0 after the correction (see the header)
};

/// How many boundary particles went each way in one correction.
struct WallCorrectionStats {
  std::size_t first_order = 0;  ///< eq. (14) from the first-order value and gradient
  std::size_t shepard = 0;      ///< Shepard fallback
  std::size_t none = 0;         ///< no fluid near the ghost node: rho0
  std::size_t clamped = 0;      ///< of the above, raised to rho0 by clamp_to_rho0
  std::size_t corrected() const { return first_order + shepard + none; }
};

/// True for the particles the correction sets: boundary kinds with a non-zero ghost offset.
template <int D>
bool has_wall_correction(const Particles<D>& P, std::size_t b) {
  return P.kind[b] != ParticleKind::fluid && P.ghost[b] != Vec<D>::Zero();
}

/// The corrected density of boundary particle b [kg/m^3] (has_wall_correction(P, b)) and, in
/// method, how it was obtained; clamped is set when clamp_to_rho0 raised it.
template <int D>
double corrected_wall_density(const Particles<D>& P, const CellList<D>& cells,
                              const GhostInterpolator<D>& gi, const InteractionParams<D>& prm,
                              const WallCorrectionParams& wc, std::size_t b, GhostMethod& method,
                              bool& clamped);

/// Sets rho_b of every boundary particle with a ghost offset (see the header). cells must have
/// been built from P.pos with a cell size >= 2 prm.h. Reads fluid particles only and writes
/// boundary particles only, so the loop is parallel without copies; the result does not depend on
/// the thread count. wc.enabled is not looked at (the caller decides whether to call).
template <int D>
WallCorrectionStats correct_wall_densities(Particles<D>& P, const CellList<D>& cells,
                                           const InteractionParams<D>& prm,
                                           const WallCorrectionParams& wc);

/// drho[b] = 0 for every particle the correction sets (has_wall_correction): their density is
/// replaced at every evaluation, so the continuity rate is ignored (see the header).
template <int D>
void zero_corrected_density_rates(const Particles<D>& P, std::vector<double>& drho);

extern template double corrected_wall_density<2>(const Particles<2>&, const CellList<2>&,
                                                 const GhostInterpolator<2>&,
                                                 const InteractionParams<2>&,
                                                 const WallCorrectionParams&, std::size_t,
                                                 GhostMethod&, bool&);
extern template double corrected_wall_density<3>(const Particles<3>&, const CellList<3>&,
                                                 const GhostInterpolator<3>&,
                                                 const InteractionParams<3>&,
                                                 const WallCorrectionParams&, std::size_t,
                                                 GhostMethod&, bool&);
extern template WallCorrectionStats correct_wall_densities<2>(Particles<2>&, const CellList<2>&,
                                                              const InteractionParams<2>&,
                                                              const WallCorrectionParams&);
extern template WallCorrectionStats correct_wall_densities<3>(Particles<3>&, const CellList<3>&,
                                                              const InteractionParams<3>&,
                                                              const WallCorrectionParams&);
extern template void zero_corrected_density_rates<2>(const Particles<2>&, std::vector<double>&);
extern template void zero_corrected_density_rates<3>(const Particles<3>&, std::vector<double>&);

}  // namespace wavebroker::sph
