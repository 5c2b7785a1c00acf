#include "sph_client/sph/wall_correction.hpp"

#include "sph_client/sph/parallel.hpp"

#include <algorithm>
#include <cassert>
#include <cstddef>

namespace wavebroker::sph {

namespace {

// The corrected density of boundary particle b [kg/m^3] (has_wall_correction(P, b)); method: how
// it was obtained; clamped: raised to rho0.
template <int D>
double corrected_wall_density(const Particles<D>& P, const CellList<D>& cells,
                              const GhostInterpolator<D>& gi, const InteractionParams<D>& prm,
                              std::size_t b, GhostMethod& method, bool& clamped) {
  assert(has_wall_correction(P, b));
  const TaitEos& eos = prm.eos;
  const Vec<D>& x_b = P.pos[b];
  const Vec<D> x_g = x_b + P.ghost[b];
  const GhostSample<D, 1> s = gi.density(P, cells, x_g);
  method = s.method;
  double rho_b = eos.rho0;
  switch (s.method) {
    case GhostMethod::first_order:
      rho_b = s.extrapolate(x_b);  // eq. (14)
      break;
    case GhostMethod::shepard:
      // Hydrostatic density difference between ghost and wall: drho = dp / c0^2 (eq. 8 at rho0).
      rho_b = s.value() + eos.rho0 * prm.gravity.dot(x_b - x_g) / (eos.c0 * eos.c0);
      break;
    case GhostMethod::none:
      break;
  }
  clamped = rho_b < eos.rho0;
  return clamped ? eos.rho0 : rho_b;
}

}  // namespace

template <int D>
WallCorrectionStats correct_wall_densities(Particles<D>& P, const CellList<D>& cells,
                                           const InteractionParams<D>& prm,
                                           const WallCorrectionParams& wc) {
  assert(prm.h > 0.0 && prm.eos.c0 > 0.0);
  assert(cells.size() == P.size() && cells.cell_size() >= 2.0 * prm.h);
  assert(P.ghost.size() == P.size());
  const GhostInterpolator<D> gi(prm.h, wc.ghost);
  // Writes rho of boundary particles only; the interpolation reads rho of fluid particles only.
  return parallel_reduce(
      P.size(), WallCorrectionStats{},
      [&](std::size_t i, WallCorrectionStats& st) {
        if (!has_wall_correction(P, i)) return;
        GhostMethod method = GhostMethod::none;
        bool was_clamped = false;
        P.rho[i] = corrected_wall_density(P, cells, gi, prm, i, method, was_clamped);
        st.first_order += method == GhostMethod::first_order ? 1 : 0;
        st.shepard += method == GhostMethod::shepard ? 1 : 0;
        st.none += method == GhostMethod::none ? 1 : 0;
        st.clamped += was_clamped ? 1 : 0;
      },
      [](WallCorrectionStats a, const WallCorrectionStats& b) {
        a.first_order += b.first_order;
        a.shepard += b.shepard;
        a.none += b.none;
        a.clamped += b.clamped;
        return a;
      });
}

template <int D>
void zero_corrected_density_rates(const Particles<D>& P, std::vector<double>& drho) {
  assert(drho.size() == P.size());
  for (std::size_t b = 0; b < P.size(); ++b) {
    if (has_wall_correction(P, b)) drho[b] = 0.0;
  }
}

template WallCorrectionStats correct_wall_densities<2>(Particles<2>&, const CellList<2>&,
                                                       const InteractionParams<2>&,
                                                       const WallCorrectionParams&);
template WallCorrectionStats correct_wall_densities<3>(Particles<3>&, const CellList<3>&,
                                                       const InteractionParams<3>&,
                                                       const WallCorrectionParams&);
template void zero_corrected_density_rates<2>(const Particles<2>&, std::vector<double>&);
template void zero_corrected_density_rates<3>(const Particles<3>&, std::vector<double>&);

}  // namespace wavebroker::sph
