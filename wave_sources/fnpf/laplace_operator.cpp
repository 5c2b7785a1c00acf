#include "wave_sources/fnpf/laplace_operator.hpp"

#include <cassert>

namespace wavebroker::waves::fnpf {

LaplaceCoefficients laplace_coefficients(const SigmaGrid& g, std::span<const double> eta,
                                         std::span<const double> eta_x,
                                         std::span<const double> eta_xx) {
  const int nx = g.nx(), nz = g.nz(), n = g.size();
  LaplaceCoefficients c;
  c.c_x.assign(n, 0.0);
  c.c_xx.assign(n, 0.0);
  c.c_xs.assign(n, 0.0);
  c.c_ss.assign(n, 0.0);
  c.c_s.assign(n, 0.0);
  c.identity.assign(n, 0);
  c.depth.resize(nx);
  c.sigma_x.resize(n);
  for (int i = 0; i < nx; ++i) {
    const double d = eta[i] + g.h[i];
    const double dxd = eta_x[i] + g.hx[i];
    c.depth[i] = d;
    for (int k = 0; k < nz; ++k) {
      const int p = g.node(i, k);
      const double s = g.sigma[k];
      const double sx = ((1.0 - s) * g.hx[i] - s * eta_x[i]) / d;
      const double sxx = ((1.0 - s) * g.hxx[i] - s * eta_xx[i]) / d - 2.0 * sx * dxd / d;
      c.sigma_x[p] = sx;
      if (k == nz - 1) {
        c.identity[p] = 1;
      } else if (k == 0) {
        c.c_x[p] = g.hx[i];
        c.c_s[p] = (1.0 + g.hx[i] * g.hx[i]) / d;
      } else {
        c.c_xx[p] = 1.0;
        c.c_xs[p] = 2.0 * sx;
        c.c_ss[p] = sx * sx + 1.0 / (d * d);
        c.c_s[p] = sxx;
      }
    }
  }
  return c;
}

void apply_laplace(const SigmaGrid& g, const DerivativeStencils& d, const LaplaceCoefficients& c,
                   const double* phi, double* out, std::vector<double>& scratch) {
  const int nx = g.nx(), nz = g.nz();
  scratch.resize(g.size());
  double* phis = scratch.data();
  for (int i = 0; i < nx; ++i) {
    const double* col = phi + static_cast<std::ptrdiff_t>(i) * nz;
    for (int k = 0; k < nz; ++k) phis[i * nz + k] = d.ds.apply(k, col);
  }
  for (int i = 0; i < nx; ++i) {
    const double* col = phi + static_cast<std::ptrdiff_t>(i) * nz;
    for (int k = 0; k < nz; ++k) {
      const int p = i * nz + k;
      if (c.identity[p]) {
        out[p] = phi[p];
        continue;
      }
      double r = c.c_s[p] * phis[p];
      if (c.c_x[p] != 0.0) r += c.c_x[p] * d.dx.apply(i, phi + k, nz);
      if (c.c_xx[p] != 0.0) {
        r += c.c_xx[p] * d.dxx.apply(i, phi + k, nz) + c.c_xs[p] * d.dx.apply(i, phis + k, nz) +
             c.c_ss[p] * d.dss.apply(k, col);
      }
      out[p] = r;
    }
  }
}

Eigen::SparseMatrix<double> assemble_laplace(const SigmaGrid& g, const DerivativeStencils& d,
                                             const LaplaceCoefficients& c) {
  const int nx = g.nx(), nz = g.nz(), n = g.size();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(n) * (d.dx.width * (d.ds.width + 2) + d.ds.width * 2));
  auto add_x = [&](int row, int i, int k, const Stencils& s, double coef) {
    for (int j = 0; j < s.width; ++j) {
      t.emplace_back(row, g.node(s.start[i] + j, k), coef * s.weight[i * s.width + j]);
    }
  };
  auto add_s = [&](int row, int i, int k, const Stencils& s, double coef) {
    for (int j = 0; j < s.width; ++j) {
      t.emplace_back(row, g.node(i, s.start[k] + j), coef * s.weight[k * s.width + j]);
    }
  };
  for (int i = 0; i < nx; ++i) {
    for (int k = 0; k < nz; ++k) {
      const int p = g.node(i, k);
      if (c.identity[p]) {
        t.emplace_back(p, p, 1.0);
        continue;
      }
      add_s(p, i, k, d.ds, c.c_s[p]);
      if (c.c_x[p] != 0.0) add_x(p, i, k, d.dx, c.c_x[p]);
      if (c.c_xx[p] != 0.0) {
        add_x(p, i, k, d.dxx, c.c_xx[p]);
        add_s(p, i, k, d.dss, c.c_ss[p]);
        for (int j = 0; j < d.dx.width; ++j) {  // D_x (D_s phi): the mixed derivative
          const int col = d.dx.start[i] + j;
          add_s(p, col, k, d.ds, c.c_xs[p] * d.dx.weight[i * d.dx.width + j]);
        }
      }
    }
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

void laplace_rhs(const SigmaGrid& g, std::span<const double> phi_surface, double* b) {
  const int nx = g.nx(), nz = g.nz();
  for (int p = 0; p < g.size(); ++p) b[p] = 0.0;
  for (int i = 0; i < nx; ++i) b[g.node(i, nz - 1)] = phi_surface[i];
}

}  // namespace wavebroker::waves::fnpf
