#include "wave_sources/fnpf/sigma_grid.hpp"

#include <stdexcept>
#include <cmath>
#include <numbers>

namespace wavebroker::waves::fnpf {

DerivativeStencils make_derivatives(const std::vector<double>& x, const std::vector<double>& sigma,
                                    int width) {
  DerivativeStencils d;
  d.dx = make_mirrored_stencils(x, width, 1);
  d.dxx = make_mirrored_stencils(x, width, 2);
  d.ds = make_stencils(sigma, width, 1);
  d.dss = make_stencils(sigma, width, 2);
  return d;
}

SigmaGrid make_sigma_grid(const SigmaGridSpec& spec, const Bathymetry& bathymetry) {
  if (!(spec.nx >= spec.width && spec.nz >= 3 && spec.width >= 3 && spec.width % 2 == 1 &&
        spec.length > 0.0)) {
    throw std::invalid_argument("fnpf grid: needs nx >= stencil width (odd, >= 3), nz >= 3, length > 0");
  }
  SigmaGrid g;
  g.spec = spec;
  g.dx = spec.length / (spec.nx - 1);
  g.x.resize(spec.nx);
  for (int i = 0; i < spec.nx; ++i) g.x[i] = spec.x0 + i * g.dx;
  g.sigma.resize(spec.nz);
  for (int k = 0; k < spec.nz; ++k) {
    const double s = static_cast<double>(k) / (spec.nz - 1);
    g.sigma[k] = spec.clustered ? std::sin(std::numbers::pi * s / 2.0) : s;
  }
  g.sigma.front() = 0.0;
  g.sigma.back() = 1.0;
  g.high = make_derivatives(g.x, g.sigma, spec.width);
  g.low = make_derivatives(g.x, g.sigma, 3);
  g.h.resize(spec.nx);
  for (int i = 0; i < spec.nx; ++i) g.h[i] = bathymetry(g.x[i]);
  g.hx.resize(spec.nx);
  g.hxx.resize(spec.nx);
  for (int i = 0; i < spec.nx; ++i) {
    g.hx[i] = g.high.dx.apply(i, g.h.data());
    g.hxx[i] = g.high.dxx.apply(i, g.h.data());
  }
  return g;
}

}  // namespace wavebroker::waves::fnpf
