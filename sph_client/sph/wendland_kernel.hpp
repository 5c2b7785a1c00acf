#pragma once
// Wendland C2 ("quintic") smoothing kernel, paper eq. (4) (Wendland 1995, paper ref. [27]):
//
//   W(r, h) = alpha_D (1 - q/2)^4 (2q + 1),   q = r/h,  0 <= q <= 2;   W = 0 for q > 2,
//   alpha_2 = 7 / (4 pi h^2),   alpha_3 = 21 / (16 pi h^3)                       [1/m^D]
//
//   dW/dr = alpha_D (-5 q) (1 - q/2)^3 / h                                       [1/m^(D+1)]
//   grad W(r_ij) = (dW/dr / r) r_ij = F(r) r_ij,  F(r) = -5 alpha_D (1 - q/2)^3 / h^2
//
// W is normalised (integral of W over the plane or space = 1), radially decreasing, C2 at q = 2
// and has dW/dr = 0 at q = 0. F(r) is finite at r = 0, so grad needs no branch there: it is the
// zero vector for r_ij = 0. The same constants appear in DualSPHysics (FunSphKernel.h):
// alpha_D = 0.557/h^2 (2-D), 0.41778/h^3 (3-D); F(0) = -2.7852/h^4, -2.08891/h^5.
//
// Sign convention (paper eqs. 5, 7, 9): with r_ab = r_a - r_b, grad(r_ab, |r_ab|) is
// nabla_a W_ab, the gradient with respect to the position of particle a. It points from a
// towards b (along -r_ab), because W decreases with r.
//
// Equations only: no loops over particles here (STYLE.md habit 2).

#include <cassert>
#include <cmath>
#include <numbers>

#include "sph_client/sph/vec.hpp"

namespace wavebroker::sph {

template <int D>
struct WendlandKernel {
  static_assert(D == 2 || D == 3, "WendlandKernel: D must be 2 or 3");

  double h;  ///< smoothing length h_SPH [m]; the paper uses h = 2 dp (table 2)

  /// Normalisation constant alpha_D [1/m^D].
  double alpha() const {
    assert(h > 0.0);
    if constexpr (D == 2) {
      return 7.0 / (4.0 * std::numbers::pi * h * h);
    } else {
      return 21.0 / (16.0 * std::numbers::pi * h * h * h);
    }
  }

  /// Radius of the compact support, 2h [m]: particles farther apart do not interact.
  double support() const { return 2.0 * h; }

  /// W(r) [1/m^D] for a distance r >= 0 [m].
  double W(double r) const {
    assert(r >= 0.0);
    const double q = r / h;
    if (q >= 2.0) return 0.0;
    const double s = 1.0 - 0.5 * q;
    const double s2 = s * s;
    return alpha() * s2 * s2 * (2.0 * q + 1.0);
  }

  /// dW/dr [1/m^(D+1)] for r >= 0 [m]; <= 0 everywhere, zero at r = 0 and r >= 2h.
  double dWdr(double r) const {
    assert(r >= 0.0);
    const double q = r / h;
    if (q >= 2.0) return 0.0;
    const double s = 1.0 - 0.5 * q;
    return alpha() * (-5.0 * q) * s * s * s / h;
  }

  /// F(r) = (dW/dr) / r [1/m^(D+2)], finite at r = 0 (where it equals -5 alpha_D / h^2).
  double grad_factor(double r) const {
    assert(r >= 0.0);
    const double q = r / h;
    if (q >= 2.0) return 0.0;
    const double s = 1.0 - 0.5 * q;
    return -5.0 * alpha() * s * s * s / (h * h);
  }

  /// F(r) as the pair loop evaluates it, for 0 <= r < 2h (the loop has checked the range):
  /// F0 (1 - r/(2h))^3 with F0 = F(0) = -5 alpha_D / h^2.
  struct GradFactor {
    double F0 = 0.0;      ///< [1/m^(D+2)]
    double inv_2h = 0.0;  ///< 1 / (2h) [1/m]
    double operator()(double r) const {
      const double s = 1.0 - r * inv_2h;
      return F0 * (s * s * s);
    }
  };
  GradFactor grad_factor_in_support() const { return {grad_factor(0.0), 1.0 / support()}; }

  /// grad W = (dW/dr) r_ij / r [1/m^(D+1)], with r = |r_ij| [m] passed in because the
  /// neighbour loop has it already. Zero vector for r_ij = 0.
  Vec<D> grad(const Vec<D>& rij, double r) const {
    assert(std::abs(r - rij.norm()) <= 1e-9 * (r + h));
    return grad_factor(r) * rij;
  }
};

/// Smoothing length h = (h/dp) dp [m] from the particle spacing dp [m] and the ratio h/dp
/// (the paper: h/dp = 2.0, table 2; DualSPHysics' <hdp>).
inline double smoothing_length(double dp, double h_over_dp) {
  assert(dp > 0.0 && h_over_dp > 0.0);
  return h_over_dp * dp;
}

/// Smoothing length from DualSPHysics' coefh [m]: h = coefh sqrt(D dp^2) = coefh sqrt(D) dp,
/// i.e. coefh sqrt(2) dp in 2-D and coefh sqrt(3) dp in 3-D (GenCase). coefh = 1 gives
/// h/dp = 1.414 in 2-D; the paper's h = 2 dp in 2-D is coefh = sqrt(2).
inline double h_from_coefh(double coefh, double dp, int D) {
  assert(coefh > 0.0 && dp > 0.0 && (D == 2 || D == 3));
  return coefh * std::sqrt(static_cast<double>(D)) * dp;
}

}  // namespace wavebroker::sph
