#include "sph_client/sph/particle_shifting.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <vector>

#include "common/input_error.hpp"
#include "sph_client/sph/wendland_kernel.hpp"

namespace wavebroker::sph {

void validate(const ShiftingParams& p) {
  if (!(p.coefficient >= 0.0 && std::isfinite(p.coefficient))) {
    throw InputError("shifting.coefficient: expected a number >= 0 (0: off)");
  }
}

template <int D>
void concentration_gradients(const Particles<D>& P, const CellList<D>& cells, double h,
                             std::vector<Vec<D>>& grad_c, std::vector<double>& div_r) {
  assert(cells.size() == P.size());
  assert(cells.cell_size() >= 2.0 * h);
  const WendlandKernel<D> kernel{h};
  grad_c.assign(P.size(), Vec<D>::Zero());
  div_r.assign(P.size(), 0.0);
  for (std::size_t a = 0; a < P.size(); ++a) {
    cells.for_each_neighbour(a, kernel.support(), [&](std::size_t b, const Vec<D>& rab, double r) {
      const double V = P.mass[b] / P.rho[b];
      const double F = kernel.grad_factor(r);  // nabla_a W_ab = F r_ab
      grad_c[a] += (V * F) * rab;
      div_r[a] -= V * F * rab.squaredNorm();   // (r_b - r_a) . F r_ab = -F |r_ab|^2
    });
  }
}

template <int D>
ShiftingStats shifting_displacements(const Particles<D>& P, const std::vector<Vec<D>>& grad_c,
                                     const std::vector<double>& div_r, double h, double dt,
                                     const ShiftingParams& params, std::vector<Vec<D>>& shift) {
  const std::size_t n = P.size();
  shift.assign(n, Vec<D>::Zero());
  ShiftingStats stats;
  if (!params.enabled()) return stats;
  assert(grad_c.size() == n && div_r.size() == n);
  const double threshold = ShiftingParams::threshold<D>();
  const double factor = -params.coefficient * h * dt;
  for (std::size_t a = 0; a < n; ++a) {
    if (P.kind[a] != ParticleKind::fluid) continue;
    if (!(div_r[a] >= threshold)) {
      ++stats.free_surface;
      continue;
    }
    shift[a] = (factor * P.vel[a].norm()) * grad_c[a];
    ++stats.shifted;
    stats.max_shift = std::max(stats.max_shift, shift[a].norm());
  }
  return stats;
}

template <int D>
ShiftingStats apply_shifting(Particles<D>& P, const std::vector<Vec<D>>& grad_c,
                             const std::vector<double>& div_r, double h, double dt,
                             const ShiftingParams& params) {
  static thread_local std::vector<Vec<D>> shift;
  const ShiftingStats stats = shifting_displacements(P, grad_c, div_r, h, dt, params, shift);
  if (stats.shifted == 0) return stats;
  for (std::size_t i = 0; i < P.size(); ++i) P.pos[i] += shift[i];
  return stats;
}

template void concentration_gradients<2>(const Particles<2>&, const CellList<2>&, double,
                                          std::vector<Vec<2>>&, std::vector<double>&);
template ShiftingStats shifting_displacements<2>(const Particles<2>&, const std::vector<Vec<2>>&,
                                                 const std::vector<double>&, double, double,
                                                 const ShiftingParams&, std::vector<Vec<2>>&);
template ShiftingStats apply_shifting<2>(Particles<2>&, const std::vector<Vec<2>>&,
                                         const std::vector<double>&, double, double,
                                         const ShiftingParams&);
template void concentration_gradients<3>(const Particles<3>&, const CellList<3>&, double,
                                          std::vector<Vec<3>>&, std::vector<double>&);
template ShiftingStats shifting_displacements<3>(const Particles<3>&, const std::vector<Vec<3>>&,
                                                 const std::vector<double>&, double, double,
                                                 const ShiftingParams&, std::vector<Vec<3>>&);
template ShiftingStats apply_shifting<3>(Particles<3>&, const std::vector<Vec<3>>&,
                                         const std::vector<double>&, double, double,
                                         const ShiftingParams&);

}  // namespace wavebroker::sph
