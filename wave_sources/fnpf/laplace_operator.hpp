#pragma once
// The sigma-transformed Laplace problem for the velocity potential phi(x, sigma) of the FNPF model
// (Engsig-Karup, Bingham & Lindberg 2009, eqs. 9-13), one row per node (i, k):
//   interior:   phi_xx + 2 sigma_x phi_xs + (sigma_x^2 + sigma_z^2) phi_ss + sigma_xx phi_s = 0
//   bed k = 0:  h_x phi_x + (1 + h_x^2)/d phi_s = 0            (phi_z + h_x phi_x = 0 at z = -h)
//   walls i = 0, nx - 1:  the interior equation with mirrored x-stencils (sigma_grid.hpp): u = 0
//   surface k = nz - 1:   phi = phi_s (the surface potential, Dirichlet)
// with d = eta + h, sigma_z = 1/d and, at fixed z,
//   sigma_x  = ((1 - sigma) h_x - sigma eta_x) / d
//   sigma_xx = ((1 - sigma) h_xx - sigma eta_xx) / d - 2 sigma_x (eta_x + h_x) / d.
// Every row is a sum c_x D_x + c_xx D_xx + c_xs D_x D_s + c_ss D_ss + c_s D_s (or the identity),
// so one set of coefficients serves the matrix-free product (the model's stencils) and the
// assembled sparse matrix (the preconditioner's low-order stencils, or a direct solve).

#include <span>
#include <vector>

#include <Eigen/SparseCore>

#include "wave_sources/fnpf/sigma_grid.hpp"

namespace wavebroker::waves::fnpf {

/// Row coefficients of every node for one free-surface shape.
struct LaplaceCoefficients {
  std::vector<double> c_x, c_xx, c_xs, c_ss, c_s;  ///< per node
  std::vector<unsigned char> identity;             ///< 1 on surface rows
  std::vector<double> depth;                       ///< d = eta + h per column [m]
  std::vector<double> sigma_x;                     ///< per node, for u = phi_x + sigma_x phi_s
};

/// Coefficients for the surface eta (with eta_x, eta_xx) on grid g; eta = 0 everywhere gives the
/// linearised operator.
LaplaceCoefficients laplace_coefficients(const SigmaGrid& g, std::span<const double> eta,
                                         std::span<const double> eta_x,
                                         std::span<const double> eta_xx);

/// out = A phi with the stencils d (matrix-free); `scratch` holds phi_s (size g.size()).
void apply_laplace(const SigmaGrid& g, const DerivativeStencils& d, const LaplaceCoefficients& c,
                   const double* phi, double* out, std::vector<double>& scratch);

/// A as a sparse matrix with the stencils d (compressed, column-major).
Eigen::SparseMatrix<double> assemble_laplace(const SigmaGrid& g, const DerivativeStencils& d,
                                             const LaplaceCoefficients& c);

/// The right-hand side: phi_s on surface rows, 0 elsewhere.
void laplace_rhs(const SigmaGrid& g, std::span<const double> phi_surface, double* b);

}  // namespace wavebroker::waves::fnpf
