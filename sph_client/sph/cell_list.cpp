#include "sph_client/sph/cell_list.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/input_error.hpp"
#include "sph_client/sph/parallel.hpp"

namespace wavebroker::sph {

template <int D>
CellList<D>::CellList(double cell_size, const Vec<D>& lower, const Vec<D>& upper)
    : cell_size_(cell_size), lower_(lower), upper_(upper) {
  if (!(cell_size > 0.0) || !std::isfinite(cell_size)) {
    std::ostringstream m;
    m << "cell list: cell size " << cell_size << " m: expected a positive finite number";
    throw InputError(m.str());
  }
  double cells = 1.0;
  double nmax = 1.0;
  for (int d = 0; d < D; ++d) {
    if (!std::isfinite(lower[d]) || !std::isfinite(upper[d]) || !(upper[d] >= lower[d])) {
      std::ostringstream m;
      m << "cell list: domain coordinate " << d << " from " << lower[d] << " to " << upper[d]
        << " m: expected finite corners with lower <= upper";
      throw InputError(m.str());
    }
    const double nd = std::max(1.0, std::ceil((upper[d] - lower[d]) / cell_size));
    cells *= nd;
    nmax = std::max(nmax, nd);
  }
  if (cells > static_cast<double>(max_cells())) {
    std::ostringstream m;
    m << "cell list: the domain holds " << cells << " cells of " << cell_size
      << " m, more than the limit of " << max_cells() << "; use a smaller domain or larger cells";
    throw InputError(m.str());
  }
  for (int d = 0; d < D; ++d) {
    n_[d] = static_cast<Index>(std::max(1.0, std::ceil((upper[d] - lower[d]) / cell_size)));
  }
  // Index with cells a little wider than cell_size: the cell coordinate s = (x - lower)/width is
  // rounded (relative error ~ DBL_EPSILON, so absolute error ~ n DBL_EPSILON), and without the
  // margin two particles a hair closer than cell_size could land two cells apart. The margin
  // 16 (n + 2) DBL_EPSILON is far below anything physical (2e-7 relative for 2^24 cells).
  inv_width_ = 1.0 / (cell_size * (1.0 + 16.0 * (nmax + 2.0) * DBL_EPSILON));
  stride_[kLast] = 1;
  for (int d = kLast - 1; d >= 0; --d) stride_[d] = stride_[d + 1] * n_[d + 1];
  for (int r = 0; r < kRows; ++r) {
    int rem = r;
    for (int d = kLast - 1; d >= 0; --d) {
      rows_[r][d] = rem % 3 - 1;
      rem /= 3;
    }
  }
  start_.assign(static_cast<std::size_t>(cells) + 1, 0);
}

template <int D>
std::array<typename CellList<D>::Index, D> CellList<D>::coords_of(const Vec<D>& p,
                                                                  bool& outside) const {
  std::array<Index, D> c;
  for (int d = 0; d < D; ++d) {
    if (!(p[d] >= lower_[d] && p[d] <= upper_[d])) outside = true;  // NaN counts as outside
    const double s = (p[d] - lower_[d]) * inv_width_;
    const double top = static_cast<double>(n_[d] - 1);
    // Clamp in double before the conversion (NaN -> 0): converting an out-of-range double to an
    // integer is undefined.
    c[d] = s >= 1.0 ? static_cast<Index>(std::floor(s < top ? s : top)) : 0;
  }
  return c;
}

template <int D>
std::array<typename CellList<D>::Index, D> CellList<D>::coords_of_cell(std::size_t c) const {
  std::array<Index, D> out;
  for (int d = kLast; d >= 0; --d) {
    out[d] = static_cast<Index>(c % n_[d]);
    c /= n_[d];
  }
  return out;
}

template <int D>
void CellList<D>::build(const std::vector<Vec<D>>& x) {
  assert(x.size() < std::numeric_limits<Index>::max());
  const std::size_t n = x.size();
  order_.resize(n);
  slot_.resize(n);
  cell_.resize(n);
  xs_.resize(n);
  outside_ = 0;
  // The cell of every particle is independent of the others: the team shares that part (the
  // result does not depend on the threads).
  outside_ = parallel_reduce(
      n, std::size_t{0},
      [&](std::size_t i, std::size_t& outside_count) {
        bool outside = false;
        const std::array<Index, D> c = coords_of(x[i], outside);
        std::size_t lin = 0;
        for (int d = 0; d < D; ++d) lin += c[d] * stride_[d];
        cell_[i] = static_cast<Index>(lin);
        outside_count += outside ? 1 : 0;
      },
      [](std::size_t a, std::size_t b) { return a + b; });
  // Counting sort: start_[c] counts cell c, the inclusive prefix sum turns it into the end of c,
  // and the scatter, run backwards, decrements each end down to the begin of its cell (keeping
  // increasing particle order within a cell).
  std::fill(start_.begin(), start_.end(), Index{0});
  for (std::size_t i = 0; i < n; ++i) ++start_[cell_[i]];
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  for (std::size_t i = n; i-- > 0;) {
    const Index a = --start_[cell_[i]];
    order_[a] = static_cast<Index>(i);
    slot_[i] = a;
    xs_[a] = x[i];
  }
  assert(start_.back() == n);
}

template <int D>
void CellList<D>::adopt_sorted_order() {
  for (std::size_t c = 0; c + 1 < start_.size(); ++c) {
    for (Index a = start_[c]; a < start_[c + 1]; ++a) {
      order_[a] = a;
      slot_[a] = a;
      cell_[a] = static_cast<Index>(c);
    }
  }
}

template class CellList<2>;
template class CellList<3>;

}  // namespace wavebroker::sph
