#pragma once
// Ghost-node interpolation: the value and gradient of a per-particle field at an arbitrary point
// x_g (a ghost node: the mirror image of a boundary or buffer particle inside the fluid) from the
// FLUID particles within 2h, with the first-order consistent correction of Liu & Liu (2006,
// paper ref. [38]), paper eqs. (10)-(13), and the Taylor shift of eq. (14) to the particle.
// Used by the wall pressure correction (paper section 3.2, wall_correction.hpp) and meant for the
// open-boundary buffers (paper section 3.1: surface elevation, pressure, velocity extrapolated).
//
// Call order:
//
//   GhostInterpolator<D> gi(h, params);                      // thresholds below
//   cells.build(P.pos);                                      // CellList<D>, cell size >= 2h
//   GhostSample<D, 1> s = gi.density(P, cells, x_g);         // rho at x_g
//   auto u = gi.sample<D>(P, cells, x_g, [&](std::size_t j) { return P.vel[j]; });  // K fields
//   double rho_b = s.extrapolate(x_b);                       // eq. (14)
//
// The system (eqs. 10-13 in particle form). With the sums over fluid j with |x_g - x_j| < 2h,
// V_j = m_j / rho_j [m^D], W_j = W(|x_g - x_j|) [1/m^D], grad W_j = nabla_g W(x_g - x_j)
// [1/m^(D+1)] (gradient with respect to the ghost node's position) and dx_j = x_j - x_g [m]:
//
//   [ sum V W        sum V W dx^T      ] [ f_g      ]   [ sum V f W      ]
//   [ sum V grad W   sum V grad W dx^T ] [ grad f_g ] = [ sum V f grad W ]          A x = b
//
// Cramer's rule on this (D+1) x (D+1) system is paper eqs. (12)-(13). It reproduces every linear
// field f = f_g + dx . grad f exactly, whatever the weights V_j and however truncated the kernel
// support (the point of the correction: a ghost node next to a free surface or an outlet has a
// truncated support, where the Shepard mean below is biased by grad f times the offset of the
// neighbours' centroid). With full support A ~ diag(1, I).
//
// Scaling. A mixes units (sum V W dx [m], sum V grad W [1/m]). It is made dimensionless with the
// length h: A_hat = S A S^-1, S = diag(1, h, ..., h); det A_hat = det A (dimensionless in any
// case) and A_hat ~ I at full support, so its infinity-norm condition number
// ||A_hat||_inf ||A_hat^-1||_inf is 1 there and unit-free everywhere. DualSPHysics' mDBC2 makes
// its condition estimate unit-free with dp^2 ||A||_inf ||A^-1||_inf instead
// (shared/notes/dualsphysics.md section 1); the limit 50 is taken over with the h scaling.
//
// How the value is obtained (GhostMethod), in this order:
//   none         no fluid neighbour, or sum V W <= none_kernel_sum: nothing to interpolate; the
//                caller supplies a default (the wall correction: rho0).
//   shepard      sum V W < shepard_kernel_sum (too thin a support for a gradient), or
//                |det A| < det_min, or cond(A_hat) > cond_max (ill-conditioned: e.g. all
//                neighbours on one line or plane, which leaves the gradient across it undefined):
//                the zeroth-order Shepard mean f_g = sum V f W / sum V W, gradient 0.
//   first_order  otherwise: x = A^-1 b, exact for linear fields.
//
// Fluid neighbours only: every particle whose kind is not ParticleKind::fluid (walls, inlet and
// outlet buffers, bodies) is left out, as DualSPHysics' InOut extrapolation does.
//
// Threads: all functions are const and read only; ghost nodes may be sampled from several
// threads at once (as long as the cell list is not rebuilt meanwhile).

#include <cstddef>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "sph_client/sph/cell_list.hpp"
#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/vec.hpp"
#include "sph_client/sph/wendland_kernel.hpp"

namespace wavebroker::sph {

/// How a ghost-node value was obtained (see the header comment).
enum class GhostMethod : std::uint8_t { first_order = 0, shepard = 1, none = 2 };

/// Thresholds of the ghost-node interpolation, all dimensionless. Defaults are DualSPHysics'
/// (shared/notes/dualsphysics.md section 1, mDBC):
struct GhostInterpolationParams {
  /// |det A| below this: Shepard. 1e-3 is mDBC's hard-coded limit: |det A| = 1 at full support
  /// (on a uniform lattice of uniform density), smaller near a free surface (tests), and it falls
  /// to 0 as the neighbours collapse onto a line or plane. (DualSPHysics' InOut
  /// default 1e+3 switches the first order off altogether; its guide recommends 1e-3 for
  /// first-order extrapolation.)
  double det_min = 1e-3;
  /// ||A_hat||_inf ||A_hat^-1||_inf above this: Shepard. mDBC2's limit 50 (there on
  /// dp^2 ||A|| ||A^-1||); about 1 at full support, larger near a free surface (tests). A small |det| alone does not say the solve is unsafe (a uniformly
  /// thin support scales det down without harming the solve) and a det above the limit can still
  /// hide one nearly dependent direction; the condition estimate catches the latter.
  double cond_max = 50.0;
  /// sum V W below this: Shepard whatever the matrix. mDBC2's 0.1: a ghost node that sees less
  /// than a tenth of a full kernel support sits at the edge of the fluid, where a fitted gradient
  /// extrapolates the few neighbours' noise (sum V W = 1 at full support).
  double shepard_kernel_sum = 0.1;
  /// sum V W at or below this: none. 0 by default: any positive sum gives a proper weighted mean
  /// of actual fluid values (DualSPHysics mDBC1: Shepard whenever sum V W > 0); a caller that
  /// wants a default value rather than a single far neighbour's value raises it.
  double none_kernel_sum = 0.0;
};

/// Result of one ghost-node interpolation of K fields.
template <int D, int K = 1>
struct GhostSample {
  using Values = Eigen::Matrix<double, K, 1>;
  using Gradients = Eigen::Matrix<double, D, K>;

  Vec<D> x_g = Vec<D>::Zero();               ///< the ghost node [m]
  Values f = Values::Zero();                 ///< f_g [field units]; 0 for none
  Gradients grad = Gradients::Zero();        ///< corrected gradient, column k for field k
                                             ///< [field units / m]; 0 for shepard and none
  GhostMethod method = GhostMethod::none;
  std::size_t neighbours = 0;                ///< fluid particles within 2h
  double kernel_sum = 0.0;                   ///< sum V W [-] (1 at full support)
  double det = 0.0;                          ///< det A [-]
  double cond = std::numeric_limits<double>::infinity();  ///< cond_inf(A_hat) [-], inf if not
                                                          ///< computed (|det| < det_min)

  /// Field k at x_o by paper eq. (14): f_o = f_g + (x_o - x_g) . grad f_g [field units]
  /// (just f_g for shepard and none, whose gradient is 0).
  double extrapolate(const Vec<D>& x_o, int k = 0) const {
    return f[k] + (x_o - x_g).dot(grad.col(k));
  }
  double value(int k = 0) const { return f[k]; }
};

/// Moments of the Liu & Liu system for K fields, accumulated over the neighbours.
template <int D, int K>
struct LiuLiuMoments {
  using Matrix = Eigen::Matrix<double, D + 1, D + 1>;
  using Rhs = Eigen::Matrix<double, D + 1, K>;

  Matrix A = Matrix::Zero();  ///< rows (sum V W, sum V grad W), see the header [mixed units]
  Rhs b = Rhs::Zero();        ///< (sum V f W, sum V f grad W) [field units times A's]
  std::size_t n = 0;

  /// Adds neighbour j: V [m^D], W [1/m^D], grad_W = nabla_g W [1/m^(D+1)], dx = x_j - x_g [m],
  /// its field values f.
  void add(double V, double W, const Vec<D>& grad_W, const Vec<D>& dx,
           const Eigen::Matrix<double, K, 1>& f) {
    Eigen::Matrix<double, D + 1, 1> w;  // (V W, V grad W)
    w[0] = V * W;
    w.template tail<D>() = V * grad_W;
    Eigen::Matrix<double, D + 1, 1> u;  // (1, dx)
    u[0] = 1.0;
    u.template tail<D>() = dx;
    A.noalias() += w * u.transpose();
    b.noalias() += w * f.transpose();
    ++n;
  }
};

/// Classification and (scaled) inverse of the system: what GhostInterpolator solves with.
template <int D>
struct GhostSystem {
  using Matrix = Eigen::Matrix<double, D + 1, D + 1>;
  GhostMethod method = GhostMethod::none;
  double kernel_sum = 0.0;
  double det = 0.0;
  double cond = std::numeric_limits<double>::infinity();
  /// For first_order: A^-1 [mixed units], so that (f_g, grad f_g) = A_inv b.
  Matrix A_inv = Matrix::Zero();
};

/// Decides how the system A (n neighbours) is solved and inverts it when first order; h [m] is
/// the scaling length. Pure function of its arguments (see the header for the rules).
template <int D>
GhostSystem<D> classify_ghost_system(const typename GhostSystem<D>::Matrix& A, std::size_t n,
                                     double h, const GhostInterpolationParams& prm);

template <int D>
class GhostInterpolator {
 public:
  /// h: smoothing length [m] > 0 (support 2h, the cell list's cell size must be >= 2h).
  explicit GhostInterpolator(double h, const GhostInterpolationParams& prm = {})
      : kernel_{h}, prm_(prm) {}

  /// K fields at x_g [m]: field(j) gives the values of fluid particle j as something an
  /// Eigen::Matrix<double, K, 1> can be built from (a double for K = 1, a Vec<D> for a
  /// velocity with K = D). Weights V_j = m_j / rho_j.
  template <int K, class Field>
  GhostSample<D, K> sample(const Particles<D>& P, const CellList<D>& cells, const Vec<D>& x_g,
                           Field&& field) const;

  /// Density at x_g [kg/m^3]: the K = 1 case with V_j rho_j = m_j (DualSPHysics' sum m W).
  GhostSample<D, 1> density(const Particles<D>& P, const CellList<D>& cells,
                            const Vec<D>& x_g) const;

  const GhostInterpolationParams& params() const { return prm_; }
  double h() const { return kernel_.h; }

 private:
  WendlandKernel<D> kernel_;
  GhostInterpolationParams prm_;
};

// ---------------------------------------------------------------------------------------------

template <int D>
template <int K, class Field>
GhostSample<D, K> GhostInterpolator<D>::sample(const Particles<D>& P, const CellList<D>& cells,
                                               const Vec<D>& x_g, Field&& field) const {
  LiuLiuMoments<D, K> mom;
  cells.for_each_near(x_g, kernel_.support(), [&](std::size_t j, const Vec<D>& r_gj, double r) {
    if (P.kind[j] != ParticleKind::fluid) return;
    const Eigen::Matrix<double, K, 1> f_j(field(j));
    // r_gj = x_g - x_j: nabla_g W = F(r) r_gj, dx = x_j - x_g = -r_gj.
    mom.add(P.mass[j] / P.rho[j], kernel_.W(r), kernel_.grad(r_gj, r), -r_gj, f_j);
  });
  const GhostSystem<D> sys = classify_ghost_system<D>(mom.A, mom.n, kernel_.h, prm_);
  GhostSample<D, K> out;
  out.x_g = x_g;
  out.method = sys.method;
  out.neighbours = mom.n;
  out.kernel_sum = sys.kernel_sum;
  out.det = sys.det;
  out.cond = sys.cond;
  if (sys.method == GhostMethod::first_order) {
    const Eigen::Matrix<double, D + 1, K> x = sys.A_inv * mom.b;
    out.f = x.row(0).transpose();
    out.grad = x.template bottomRows<D>();
  } else if (sys.method == GhostMethod::shepard) {
    out.f = mom.b.row(0).transpose() / sys.kernel_sum;  // sum V f W / sum V W
  }
  return out;
}

extern template GhostSystem<2> classify_ghost_system<2>(const GhostSystem<2>::Matrix&,
                                                        std::size_t, double,
                                                        const GhostInterpolationParams&);
extern template GhostSystem<3> classify_ghost_system<3>(const GhostSystem<3>::Matrix&,
                                                        std::size_t, double,
                                                        const GhostInterpolationParams&);
extern template class GhostInterpolator<2>;
extern template class GhostInterpolator<3>;

}  // namespace wavebroker::sph
