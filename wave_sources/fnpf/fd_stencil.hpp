#pragma once
// Finite-difference weights on arbitrary nodes (Fornberg 1988, "Generation of finite difference
// formulas on arbitrarily spaced grids", Math. Comp. 51:699-706) and the per-node stencils of a
// 1D grid: each node uses the `width` nearest nodes, centred where it can and one-sided (same
// width) near the ends, as OceanWave3D does. A centred stencil of width r = 2a + 1 is of order 2a
// for the first and second derivatives; one-sided ones lose one order for the second derivative.

#include <span>
#include <vector>

namespace wavebroker::waves::fnpf {

/// Weights c[j] such that f^(m)(x0) ~ sum_j c[j] f(nodes[j]), m = 0 (interpolation), 1, 2, ...
std::vector<double> fd_weights(double x0, std::span<const double> nodes, int m);

/// Stencils of one derivative order on a 1D grid of n nodes.
struct Stencils {
  int width = 0;                ///< nodes per stencil
  std::vector<int> start;       ///< start[i]: first node of node i's stencil
  std::vector<double> weight;   ///< weight[i * width + j] multiplies node start[i] + j

  /// sum_j weight f(start + j), f strided by `stride` doubles.
  double apply(int i, const double* f, int stride = 1) const {
    const double* w = &weight[static_cast<std::size_t>(i) * width];
    const double* g = f + static_cast<std::ptrdiff_t>(start[i]) * stride;
    double s = 0.0;
    for (int j = 0; j < width; ++j) s += w[j] * g[static_cast<std::ptrdiff_t>(j) * stride];
    return s;
  }
};

/// Derivative-m stencils of `width` nodes (at most nodes.size()) at every node of `nodes`.
Stencils make_stencils(std::span<const double> nodes, int width, int m);

/// Centred stencils on a uniform grid whose ends are symmetry planes (reflective walls): values
/// beyond an end are the mirror images f(-j) = f(j), folded back onto the grid, so odd
/// derivatives vanish at the ends and every node keeps the centred order. Needs n >= width.
Stencils make_mirrored_stencils(std::span<const double> nodes, int width, int m);

/// First node of the `width`-node window nearest to x on sorted nodes (for interpolation).
int window_start(std::span<const double> nodes, double x, int width);

}  // namespace wavebroker::waves::fnpf
