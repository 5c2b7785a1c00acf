#include "sph_client/sph/ghost_interpolation.hpp"

#include <cassert>
#include <cmath>

#include <Eigen/LU>

namespace wavebroker::sph {

template <int D>
GhostSystem<D> classify_ghost_system(const typename GhostSystem<D>::Matrix& A, std::size_t n,
                                     double h, const GhostInterpolationParams& prm) {
  using Matrix = typename GhostSystem<D>::Matrix;
  assert(h > 0.0);
  GhostSystem<D> sys;
  sys.kernel_sum = A(0, 0);  // sum V W
  if (n == 0 || !(sys.kernel_sum > prm.none_kernel_sum)) {
    sys.method = GhostMethod::none;
    return sys;
  }
  sys.method = GhostMethod::shepard;
  if (sys.kernel_sum < prm.shepard_kernel_sum) return sys;

  // A_hat = S A S^-1, S = diag(1, h, .., h): row 0 of the dx block divided by h, column 0 of the
  // grad W block multiplied by h; the (grad W, dx) block is dimensionless already.
  Matrix A_hat = A;
  A_hat.row(0).template tail<D>() /= h;
  A_hat.col(0).template tail<D>() *= h;
  sys.det = A_hat.determinant();
  if (!(std::abs(sys.det) >= prm.det_min)) return sys;  // NaN counts as ill-conditioned
  const Matrix inv_hat = A_hat.inverse();
  const auto norm_inf = [](const Matrix& M) { return M.cwiseAbs().rowwise().sum().maxCoeff(); };
  sys.cond = norm_inf(A_hat) * norm_inf(inv_hat);
  if (!(sys.cond <= prm.cond_max)) return sys;

  // A^-1 = S^-1 A_hat^-1 S: rows 1..D divided by h, columns 1..D multiplied by h.
  sys.A_inv = inv_hat;
  sys.A_inv.template bottomRows<D>() /= h;
  sys.A_inv.template rightCols<D>() *= h;
  sys.method = GhostMethod::first_order;
  return sys;
}

template <int D>
GhostSample<D, 1> GhostInterpolator<D>::density(const Particles<D>& P, const CellList<D>& cells,
                                                const Vec<D>& x_g) const {
  return sample<1>(P, cells, x_g, [&P](std::size_t j) { return P.rho[j]; });
}

template GhostSystem<2> classify_ghost_system<2>(const GhostSystem<2>::Matrix&, std::size_t,
                                                 double, const GhostInterpolationParams&);
template GhostSystem<3> classify_ghost_system<3>(const GhostSystem<3>::Matrix&, std::size_t,
                                                 double, const GhostInterpolationParams&);
template class GhostInterpolator<2>;
template class GhostInterpolator<3>;

}  // namespace wavebroker::sph
