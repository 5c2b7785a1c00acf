#include "wave_sources/fnpf/gmres.hpp"

#include <cmath>

namespace wavebroker::waves::fnpf {
namespace {

double dot(const std::vector<double>& a, const std::vector<double>& b, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

GmresResult Gmres::solve(const LinearMap& a, const LinearMap& m_inv, const double* b, double* x,
                         double tol, int max_iterations) {
  const int n = n_, m = m_;
  if (v_.size() != static_cast<std::size_t>(m + 1)) {
    v_.assign(m + 1, std::vector<double>(n));
    z_.assign(m, std::vector<double>(n));
  }
  h_.assign(static_cast<std::size_t>(m + 1) * m, 0.0);
  cs_.assign(m, 0.0);
  sn_.assign(m, 0.0);
  g_.assign(m + 1, 0.0);
  y_.assign(m, 0.0);
  r_.resize(n);
  w_.resize(n);
  GmresResult res;
  double bnorm = 0.0;
  for (int i = 0; i < n; ++i) bnorm += b[i] * b[i];
  bnorm = std::sqrt(bnorm);
  if (bnorm == 0.0) {
    for (int i = 0; i < n; ++i) x[i] = 0.0;
    res.converged = true;
    return res;
  }
  auto H = [&](int i, int j) -> double& { return h_[static_cast<std::size_t>(i) * m + j]; };
  while (true) {
    a(x, w_.data());
    for (int i = 0; i < n; ++i) r_[i] = b[i] - w_[i];
    const double beta = std::sqrt(dot(r_, r_, n));
    res.residual = beta / bnorm;
    if (res.residual <= tol) {
      res.converged = true;
      return res;
    }
    if (res.iterations >= max_iterations) return res;
    for (int i = 0; i < n; ++i) v_[0][i] = r_[i] / beta;
    g_.assign(m + 1, 0.0);
    g_[0] = beta;
    int j = 0;
    for (; j < m && res.iterations < max_iterations; ++j) {
      m_inv(v_[j].data(), z_[j].data());
      a(z_[j].data(), w_.data());
      for (int i = 0; i <= j; ++i) {  // modified Gram-Schmidt
        H(i, j) = dot(w_, v_[i], n);
        for (int q = 0; q < n; ++q) w_[q] -= H(i, j) * v_[i][q];
      }
      H(j + 1, j) = std::sqrt(dot(w_, w_, n));
      if (H(j + 1, j) != 0.0) {
        for (int q = 0; q < n; ++q) v_[j + 1][q] = w_[q] / H(j + 1, j);
      }
      for (int i = 0; i < j; ++i) {  // earlier Givens rotations
        const double t = cs_[i] * H(i, j) + sn_[i] * H(i + 1, j);
        H(i + 1, j) = -sn_[i] * H(i, j) + cs_[i] * H(i + 1, j);
        H(i, j) = t;
      }
      const double den = std::hypot(H(j, j), H(j + 1, j));
      cs_[j] = H(j, j) / den;
      sn_[j] = H(j + 1, j) / den;
      H(j, j) = den;
      H(j + 1, j) = 0.0;
      g_[j + 1] = -sn_[j] * g_[j];
      g_[j] *= cs_[j];
      ++res.iterations;
      if (std::abs(g_[j + 1]) / bnorm <= tol) {
        ++j;
        break;
      }
    }
    for (int i = j - 1; i >= 0; --i) {  // back substitution, then x += Z y
      double s = g_[i];
      for (int q = i + 1; q < j; ++q) s -= H(i, q) * y_[q];
      y_[i] = s / H(i, i);
    }
    for (int i = 0; i < j; ++i) {
      for (int q = 0; q < n; ++q) x[q] += y_[i] * z_[i][q];
    }
  }
}

}  // namespace wavebroker::waves::fnpf
