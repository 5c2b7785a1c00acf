#pragma once
// Block-tridiagonal LU (block Thomas algorithm) for matrices whose unknowns come in columns of m
// (index i * m + k) coupled only to the neighbouring columns: the FNPF preconditioner, the
// linearised Laplace operator with 3-point stencils. With blocks L_i, D_i, U_i:
//   S_0 = D_0,  C_i = S_i^-1 U_i,  S_i+1 = D_i+1 - L_i+1 C_i                        (factorise)
//   y_i = S_i^-1 b_i - (S_i^-1 L_i) y_i-1,  x_i = y_i - C_i x_i+1                   (solve)
// with S_i^-1 kept as dense m x m matrices: 3 m^2 multiply-adds per column and solve.
// Decision: cheaper than a general sparse LU's triangular solves for these operators (bench/).
// No pivoting across columns: meant for the block-diagonally dominant operators it serves.

#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace wavebroker::waves::fnpf {

class BlockTridiagonalLU {
 public:
  /// Throws std::invalid_argument when `a` couples columns further apart than one, or
  /// std::runtime_error when a pivot block is singular.
  BlockTridiagonalLU(const Eigen::SparseMatrix<double>& a, int block);

  /// out = A^-1 in (both n = columns * block).
  void solve(const double* in, double* out) const;

 private:
  int n_, m_;
  std::vector<Eigen::MatrixXd> inv_s_;      // S_i^-1
  std::vector<Eigen::MatrixXd> inv_s_l_;    // S_i^-1 L_i (i >= 1)
  std::vector<Eigen::MatrixXd> c_;          // C_i = S_i^-1 U_i (i < n - 1)
};

}  // namespace wavebroker::waves::fnpf
