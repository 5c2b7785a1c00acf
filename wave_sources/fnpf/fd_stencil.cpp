#include "wave_sources/fnpf/fd_stencil.hpp"

#include <algorithm>
#include <cassert>
#include <stdexcept>

namespace wavebroker::waves::fnpf {

std::vector<double> fd_weights(double x0, std::span<const double> nodes, int m) {
  // Fornberg's recursion: delta[k][j] for derivative order k, built node by node.
  const int n = static_cast<int>(nodes.size());
  assert(n >= 1 && m >= 0 && m < n);
  std::vector<std::vector<double>> prev(m + 1, std::vector<double>(n, 0.0));
  std::vector<std::vector<double>> cur = prev;
  cur[0][0] = 1.0;
  double c1 = 1.0;
  for (int i = 1; i < n; ++i) {
    prev = cur;
    double c2 = 1.0;
    for (int j = 0; j < i; ++j) {
      const double c3 = nodes[i] - nodes[j];
      c2 *= c3;
      for (int k = std::min(i, m); k >= 0; --k) {
        cur[k][j] = ((nodes[i] - x0) * prev[k][j] - (k > 0 ? k * prev[k - 1][j] : 0.0)) / c3;
      }
    }
    for (int k = std::min(i, m); k >= 0; --k) {
      cur[k][i] = c1 / c2 *
                  ((k > 0 ? k * prev[k - 1][i - 1] : 0.0) - (nodes[i - 1] - x0) * prev[k][i - 1]);
    }
    c1 = c2;
  }
  return cur[m];
}

int window_start(std::span<const double> nodes, double x, int width) {
  const int n = static_cast<int>(nodes.size());
  const int lo = static_cast<int>(std::upper_bound(nodes.begin(), nodes.end(), x) - nodes.begin()) - 1;
  int s = lo - (width - 1) / 2;  // lo and lo + 1 bracket x; centre the window on them
  if (width % 2 == 0) s = lo - width / 2 + 1;
  return std::clamp(s, 0, n - width);
}

Stencils make_stencils(std::span<const double> nodes, int width, int m) {
  const int n = static_cast<int>(nodes.size());
  Stencils s;
  s.width = std::min(width, n);
  s.start.resize(n);
  s.weight.resize(static_cast<std::size_t>(n) * s.width);
  const int half = (s.width - 1) / 2;
  for (int i = 0; i < n; ++i) {
    s.start[i] = std::clamp(i - half, 0, n - s.width);
    const auto w = fd_weights(nodes[i], nodes.subspan(s.start[i], s.width), m);
    std::copy(w.begin(), w.end(), s.weight.begin() + static_cast<std::ptrdiff_t>(i) * s.width);
  }
  return s;
}

Stencils make_mirrored_stencils(std::span<const double> nodes, int width, int m) {
  const int n = static_cast<int>(nodes.size());
  if (n < width || width % 2 == 0) {
    throw std::invalid_argument("make_mirrored_stencils: needs an odd width of at most the node count");
  }
  const double dx = (nodes.back() - nodes.front()) / (n - 1);
  const int half = width / 2;
  std::vector<double> offsets(width);
  for (int j = 0; j < width; ++j) offsets[j] = (j - half) * dx;
  const auto centred = fd_weights(0.0, offsets, m);
  Stencils s;
  s.width = width;
  s.start.resize(n);
  s.weight.assign(static_cast<std::size_t>(n) * width, 0.0);
  for (int i = 0; i < n; ++i) {
    s.start[i] = std::clamp(i - half, 0, n - width);
    for (int j = 0; j < width; ++j) {
      int node = i - half + j;
      if (node < 0) node = -node;                       // mirror at the first node
      if (node > n - 1) node = 2 * (n - 1) - node;      // and at the last
      const int slot = node - s.start[i];
      assert(slot >= 0 && slot < width);
      s.weight[static_cast<std::size_t>(i) * width + slot] += centred[j];
    }
  }
  return s;
}

}  // namespace wavebroker::waves::fnpf
