#pragma once
// The (x, sigma) grid of the 2D FNPF model (Engsig-Karup, Bingham & Lindberg 2009, J. Comput.
// Phys. 228:2100): nx uniform columns over [x0, x0 + length], nz levels sigma_k in [0, 1] from the
// bed (sigma = 0) to the free surface (sigma = 1), where sigma = (z + h) / (eta + h). Levels are
// uniform or clustered towards the surface, sigma_k = sin(pi k / (2 (nz - 1))) as in OceanWave3D.
// Node (i, k) is stored at i * nz + k (a column's levels are contiguous).
//
// The flume ends are reflective walls, taken as symmetry planes: x-stencils are centred
// everywhere, with the values beyond an end mirrored (fd_stencil.hpp), which gives u = phi_x = 0
// and eta_x = 0 there and keeps the design order up to the wall (one-sided stencils with u = 0
// cost GMRES iterations and stability: docs/decisions.md FN-1). The bed is mirrored too, so a slope
// that reaches a wall is flat at the wall. The still-water depth and its derivatives are taken at
// the nodes by the grid's own stencils.

#include <vector>

#include "wave_sources/fnpf/bathymetry.hpp"
#include "wave_sources/fnpf/fd_stencil.hpp"

namespace wavebroker::waves::fnpf {

struct SigmaGridSpec {
  double x0 = 0.0;         ///< [m] first column
  double length = 0.0;     ///< [m] last column at x0 + length
  int nx = 0;              ///< columns (>= width)
  int nz = 0;              ///< levels, bed and surface included (>= 3)
  bool clustered = true;   ///< sine clustering towards the surface
  int width = 7;           ///< stencil width (odd, >= 3): order width - 1
};

/// One operator set: first and second derivatives in x (mirrored at the ends) and in sigma.
struct DerivativeStencils {
  Stencils dx, dxx, ds, dss;
};

struct SigmaGrid {
  SigmaGridSpec spec;
  double dx = 0.0;             ///< [m]
  std::vector<double> x;       ///< [m] column positions
  std::vector<double> sigma;   ///< levels, sigma[0] = 0, sigma[nz - 1] = 1
  std::vector<double> h, hx, hxx;  ///< [m], [-], [1/m] at each column
  DerivativeStencils high;     ///< the model's operators (spec.width)
  DerivativeStencils low;      ///< 3-point, 2nd order (the preconditioner's)

  int nx() const { return spec.nx; }
  int nz() const { return spec.nz; }
  int size() const { return spec.nx * spec.nz; }
  int node(int i, int k) const { return i * spec.nz + k; }
};

DerivativeStencils make_derivatives(const std::vector<double>& x, const std::vector<double>& sigma,
                                    int width);

/// Throws std::invalid_argument on impossible specs (the spec reader checks them before).
SigmaGrid make_sigma_grid(const SigmaGridSpec& spec, const Bathymetry& bathymetry);

}  // namespace wavebroker::waves::fnpf
