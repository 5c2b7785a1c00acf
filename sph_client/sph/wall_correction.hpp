#pragma once
// Wall pressure correction, paper section 3.2 "Fixed boundary condition with pressure
// correction" (DualSPHysics' mDBC, shared/notes/dualsphysics.md section 1; after Marrone et al.,
// paper ref. [40]): a dynamic boundary particle's density is extrapolated from the fluid through
// its ghost node instead of following the continuity equation, so that the fluid next to it sees
// the pressure it would see in more fluid (plain DBC pushes the fluid away and carries noisy
// pressures).
//
// For every boundary particle b (kind != fluid) with a non-zero ghost offset (Particles::ghost):
//
//   x_g   = x_b + ghost_b                     ghost node, mirror image of x_b in the fluid
//   rho_g, grad rho_g                         GhostInterpolator::density at x_g (eqs. 10-13)
//   first_order:  rho_b = rho_g + grad rho_g . (x_b - x_g)                      paper eq. (14)
//   shepard:      rho_b = rho_g + rho0 g . (x_b - x_g) / c0^2     (the hydrostatic difference)
//   none:         rho_b = rho0
//   then          rho_b = max(rho_b, rho0)
//
// Decisions: the Shepard fallback adds the hydrostatic density difference between ghost and wall
// (dp/drho = c0^2 near rho0, eq. 8), as mDBC2 does; the clamp at rho0 keeps a wall from
// mirroring the fluid's tension and pulling it in (DualSPHysics clamps too). The correction
// replaces rho_b at every rate evaluation, so the continuity rate of a corrected particle is
// zeroed (zero_corrected_density_rates). Walls are fixed: v_b = 0. The case runner gives ghost
// nodes to the bodies' particles only; walls keep plain DBC (docs/decisions.md).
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
  bool enabled = false;  ///< off: plain DBC everywhere
  GhostInterpolationParams ghost;  ///< thresholds of the ghost-node interpolation
};

/// How many boundary particles went each way in one correction.
struct WallCorrectionStats {
  std::size_t first_order = 0;  ///< eq. (14) from the first-order value and gradient
  std::size_t shepard = 0;      ///< Shepard fallback
  std::size_t none = 0;         ///< no fluid near the ghost node: rho0
  std::size_t clamped = 0;      ///< of the above, raised to rho0
  std::size_t corrected() const { return first_order + shepard + none; }
};

/// True for the particles the correction sets: boundary kinds with a non-zero ghost offset.
template <int D>
bool has_wall_correction(const Particles<D>& P, std::size_t b) {
  return P.kind[b] != ParticleKind::fluid && P.ghost[b] != Vec<D>::Zero();
}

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

extern template WallCorrectionStats correct_wall_densities<2>(Particles<2>&, const CellList<2>&,
                                                              const InteractionParams<2>&,
                                                              const WallCorrectionParams&);
extern template WallCorrectionStats correct_wall_densities<3>(Particles<3>&, const CellList<3>&,
                                                              const InteractionParams<3>&,
                                                              const WallCorrectionParams&);
extern template void zero_corrected_density_rates<2>(const Particles<2>&, std::vector<double>&);
extern template void zero_corrected_density_rates<3>(const Particles<3>&, std::vector<double>&);

}  // namespace wavebroker::sph
