#include "wave_sources/fnpf/block_tridiagonal.hpp"

#include <stdexcept>
#include <string>

namespace wavebroker::waves::fnpf {

BlockTridiagonalLU::BlockTridiagonalLU(const Eigen::SparseMatrix<double>& a, int block)
    : n_(static_cast<int>(a.rows()) / block), m_(block) {
  const int n = n_, m = m_;
  if (a.rows() != a.cols() || a.rows() != static_cast<Eigen::Index>(n) * m) {
    throw std::invalid_argument("BlockTridiagonalLU: size is not a multiple of the block");
  }
  std::vector<Eigen::MatrixXd> lower(n, Eigen::MatrixXd::Zero(m, m)), diag = lower, upper = lower;
  for (int col = 0; col < a.outerSize(); ++col) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, col); it; ++it) {
      const int bi = static_cast<int>(it.row()) / m, bj = static_cast<int>(it.col()) / m;
      const int r = static_cast<int>(it.row()) % m, c = static_cast<int>(it.col()) % m;
      if (bj == bi) {
        diag[bi](r, c) = it.value();
      } else if (bj == bi - 1) {
        lower[bi](r, c) = it.value();
      } else if (bj == bi + 1) {
        upper[bi](r, c) = it.value();
      } else if (it.value() != 0.0) {
        throw std::invalid_argument("BlockTridiagonalLU: entry couples columns " + std::to_string(bi) +
                                    " and " + std::to_string(bj));
      }
    }
  }
  inv_s_.resize(n);
  inv_s_l_.resize(n);
  c_.resize(n);
  Eigen::MatrixXd s = diag[0];
  for (int i = 0; i < n; ++i) {
    if (i > 0) s = diag[i] - lower[i] * c_[i - 1];
    Eigen::FullPivLU<Eigen::MatrixXd> lu(s);
    if (!lu.isInvertible()) {
      throw std::runtime_error("BlockTridiagonalLU: singular pivot block at column " + std::to_string(i));
    }
    inv_s_[i] = lu.inverse();
    if (i > 0) inv_s_l_[i] = inv_s_[i] * lower[i];
    if (i < n - 1) c_[i] = inv_s_[i] * upper[i];
  }
}

void BlockTridiagonalLU::solve(const double* in, double* out) const {
  const int n = n_, m = m_;
  using Map = Eigen::Map<Eigen::VectorXd>;
  using ConstMap = Eigen::Map<const Eigen::VectorXd>;
  for (int i = 0; i < n; ++i) {
    Map y(out + static_cast<std::ptrdiff_t>(i) * m, m);
    y.noalias() = inv_s_[i] * ConstMap(in + static_cast<std::ptrdiff_t>(i) * m, m);
    if (i > 0) y.noalias() -= inv_s_l_[i] * ConstMap(out + static_cast<std::ptrdiff_t>(i - 1) * m, m);
  }
  for (int i = n - 2; i >= 0; --i) {
    Map(out + static_cast<std::ptrdiff_t>(i) * m, m).noalias() -=
        c_[i] * ConstMap(out + static_cast<std::ptrdiff_t>(i + 1) * m, m);
  }
}

}  // namespace wavebroker::waves::fnpf
