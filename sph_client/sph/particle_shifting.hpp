#pragma once
// Particle shifting (Lind et al. 2012, J. Comput. Phys. 231; DualSPHysics' Shifting,
// shared/notes/dualsphysics.md section 2): after each time step every fluid particle away from
// the free surface is moved a little down the gradient of the particle concentration, so that
// the particles stay evenly spaced:
//
//   grad C_a = sum_b V_b nabla_a W_ab                    (every neighbour within 2h, any kind)
//   div r_a  = sum_b V_b (r_b - r_a) . nabla_a W_ab      (2 in a full 2-D support, 3 in 3-D)
//   delta r_a = -A h |v_a| dt grad C_a       when div r_a >= threshold (else 0: free surface)
//
// with V_b = m_b / rho_b, A = coefficient (DualSPHysics' ShiftCoef = -A, its default -2) and
// the free-surface threshold of DualSPHysics' ShiftTFS. Velocity and density are left as they are
// (as DualSPHysics does). Only fluid particles are shifted; the sums come from the last rate
// evaluation of the step (solver.hpp).
//
// Why: with the continuity density a uniform pressure exerts no force whatever the spacing, so
// particles entering through open boundaries let close pairs form and the fluid pack closer
// without a pressure response; shifting keeps the number density at what the density says.
// Threshold: on a lattice with h = 2 dp the top three rows have div r = 1.18, 1.63, 1.94 and the
// interior 2; 1.95 leaves the top three rows alone (DualSPHysics' 1.5 shifts the second row up
// out of the water: docs/decisions.md). 3-D: DualSPHysics' 2.75.

#include <cstddef>
#include <vector>

#include "sph_client/sph/cell_list.hpp"
#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/vec.hpp"

namespace wavebroker::sph {

struct ShiftingParams {
  double coefficient = 0.0;  ///< A >= 0 [-]; 0 switches shifting off (DualSPHysics: 2)

  bool enabled() const { return coefficient > 0.0; }
  /// div r below this marks a free-surface particle, which is not shifted [-].
  template <int D>
  static constexpr double threshold() {
    return D == 2 ? 1.95 : 2.75;
  }
};

/// What one application did.
struct ShiftingStats {
  std::size_t shifted = 0;       ///< fluid particles moved
  std::size_t free_surface = 0;  ///< fluid particles left alone (div r below the threshold)
  double max_shift = 0.0;        ///< largest |delta r| [m]
};

/// Throws InputError (naming the field) when the coefficient is negative or not finite.
void validate(const ShiftingParams& params);

/// grad C and div r of every particle (the header's sums, every neighbour within 2h, any kind),
/// gathered per particle from cells built on P.pos; h the smoothing length [m]. The solver takes
/// the same sums from its pair loop instead (compute_rates with InteractionParams::concentration,
/// equal to round-off, tests); this is the reference.
template <int D>
void concentration_gradients(const Particles<D>& P, const CellList<D>& cells, double h,
                             std::vector<Vec<D>>& grad_c, std::vector<double>& div_r);

/// delta r of every particle (zero for non-fluid and free-surface particles) from grad C and
/// div r, the current velocities, h [m] and the step dt [s]. shift is resized to P.size().
template <int D>
ShiftingStats shifting_displacements(const Particles<D>& P, const std::vector<Vec<D>>& grad_c,
                                     const std::vector<double>& div_r, double h, double dt,
                                     const ShiftingParams& params, std::vector<Vec<D>>& shift);

/// shifting_displacements, then P.pos += delta r.
template <int D>
ShiftingStats apply_shifting(Particles<D>& P, const std::vector<Vec<D>>& grad_c,
                             const std::vector<double>& div_r, double h, double dt,
                             const ShiftingParams& params);

extern template void concentration_gradients<2>(const Particles<2>&, const CellList<2>&, double,
                                                 std::vector<Vec<2>>&, std::vector<double>&);
extern template void concentration_gradients<3>(const Particles<3>&, const CellList<3>&, double,
                                                 std::vector<Vec<3>>&, std::vector<double>&);
extern template ShiftingStats shifting_displacements<2>(const Particles<2>&,
                                                        const std::vector<Vec<2>>&,
                                                        const std::vector<double>&, double, double,
                                                        const ShiftingParams&, std::vector<Vec<2>>&);
extern template ShiftingStats shifting_displacements<3>(const Particles<3>&,
                                                        const std::vector<Vec<3>>&,
                                                        const std::vector<double>&, double, double,
                                                        const ShiftingParams&, std::vector<Vec<3>>&);
extern template ShiftingStats apply_shifting<2>(Particles<2>&, const std::vector<Vec<2>>&,
                                                const std::vector<double>&, double, double,
                                                const ShiftingParams&);
extern template ShiftingStats apply_shifting<3>(Particles<3>&, const std::vector<Vec<3>>&,
                                                const std::vector<double>&, double, double,
                                                const ShiftingParams&);

}  // namespace wavebroker::sph
