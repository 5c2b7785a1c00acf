#pragma once
// Cell-list neighbour search: a uniform grid of cubic cells of side >= the kernel support 2h over
// the box [lower, upper], with the particle indices counting-sorted by cell. Any two particles
// closer than the cell size lie in the same or in adjacent cells, so a search visits only the 3^D
// cells around a particle (the 3^D - 1 neighbours and its own cell), and the pair loop only half of
// them.
//
// Call order:
//
//   CellList<2> cells(cell_size, lower, upper);   // the grid; throws InputError on a bad box
//   cells.build(x);                               // every step (or whenever particles moved)
//   cells.for_each_pair(2 * h, [&](i, j, rij, r) { ... });        // force loop, each pair once
//   cells.for_each_neighbour(i, 2 * h, [&](j, rij, r) { ... });   // per-particle, thread-safe
//   // or, for a parallel pair loop over slots (compute_rates): for each colour, concurrently
//   // over cells.colour_blocks(colour, ...), for each cell c of a block and slot a in c,
//   // the slots b of cells.forward_stencil(c), positions in cells.sorted_positions()
//   // optionally, now and then, for memory locality:
//   apply_order(cells.order(), field, scratch);   // for every particle field, x included
//   cells.adopt_sorted_order();                   // particle k is now the k-th in cell order
//
// Neighbour criterion: rij = x_i - x_j computed in double, j is a neighbour of i when
// rij.squaredNorm() < radius^2 (strictly), for j != i; radius <= cell_size (asserted).
//
// Cells are numbered in row-major order, the last coordinate fastest, as the C array
// cell[n_0][n_1]...: c = (c_0 n_1 + c_1) n_2 + c_2 in 3-D, c = c_0 n_1 + c_1 in 2-D (x, z: each
// vertical column of cells is contiguous). Within a cell, particles keep increasing index order,
// so the sort is deterministic.
//
// Particles outside the box (and non-finite positions) are clamped into the nearest edge cells:
// the search stays exact for them (only slower if many pile up there), and outside_count()
// reports how many there were at the last build, so the solver can decide to remove them.
//
// Buffers are kept between builds: a rebuild with no more particles than before allocates nothing.
// build() computes the particles' cells on the thread team when there are many (parallel.hpp; the
// result does not depend on the thread count). The for_each_* functions are const and touch no
// shared mutable state; for_each_neighbour may be called from several threads at once (as long
// as nobody builds meanwhile).

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "sph_client/sph/vec.hpp"

namespace wavebroker::sph {

template <int D>
class CellList {
  static_assert(D == 2 || D == 3, "CellList: D must be 2 or 3");

 public:
  using Index = std::uint32_t;  ///< particle index, slot in order(), or cell offset

  /// The grid over the box [lower, upper] [m] with cells of side cell_size [m] (>= the kernel
  /// support 2h). Throws InputError when cell_size is not positive and finite, when
  /// upper < lower in some coordinate, or when the grid would have more than max_cells() cells.
  CellList(double cell_size, const Vec<D>& lower, const Vec<D>& upper);

  /// Sorts the particles at positions x [m] by cell. x may be empty. The list keeps its own copy
  /// of the positions in cell order, so x may change afterwards (the list then describes the
  /// positions at the time of the build).
  void build(const std::vector<Vec<D>>& x);

  /// After every particle field has been permuted with apply_order(order(), ...): renumbers the
  /// particles so that particle k is the k-th in cell order, making order() the identity. The
  /// neighbour sets are unchanged, no rebuild is needed.
  void adopt_sorted_order();

  /// Calls f(j, rij, r) for every particle j != i with |rij|^2 < radius^2, rij = x_i - x_j [m],
  /// r = |rij| [m]; signature f(Index j, const Vec<D>& rij, double r). Order: by cell, then by
  /// slot. radius <= cell_size().
  template <class F>
  void for_each_neighbour(std::size_t i, double radius, F&& f) const;

  /// Calls f(i, j, rij, r) once for every unordered pair {i, j} with |rij|^2 < radius^2,
  /// rij = x_i - x_j, r = |rij|; signature f(Index i, Index j, const Vec<D>& rij, double r).
  /// Serial: visits each cell's own pairs and its forward half of the 3^D stencil.
  template <class F>
  void for_each_pair(double radius, F&& f) const;

  /// Particle indices sorted by cell (a permutation of 0..size()-1): slot k holds particle
  /// order()[k]. To reorder a field: new[k] = old[order()[k]] (apply_order).
  const std::vector<Index>& order() const { return order_; }
  /// Slots [cell_begin(c), cell_end(c)) of order() hold the particles of cell c.
  Index cell_begin(std::size_t c) const { return start_[c]; }
  Index cell_end(std::size_t c) const { return start_[c + 1]; }
  /// Cell of particle i at the last build.
  Index cell_of(std::size_t i) const { return cell_[i]; }

  std::size_t size() const { return order_.size(); }
  std::size_t cell_count() const { return start_.size() - 1; }
  /// Cells along each coordinate.
  const std::array<Index, D>& cells_per_dim() const { return n_; }
  double cell_size() const { return cell_size_; }
  /// Particles outside [lower, upper] (or at non-finite positions) at the last build.
  std::size_t outside_count() const { return outside_; }

  /// Upper bound on the number of cells (2^28: 1 GiB of offsets).
  static constexpr std::size_t max_cells() { return std::size_t{1} << 28; }

  /// Positions at the last build in slot order [m]: sorted_positions()[k] is the position of
  /// particle order()[k]. A pair loop over slots streams through it.
  const std::vector<Vec<D>>& sorted_positions() const { return xs_; }

  // ---- Building blocks of a parallel pair loop (compute_rates) -------------------------------
  //
  // Forward half stencil of a cell: the pairs {a, b} of the whole list are, once each, a slot a
  // of cell c with a slot b in [a + 1, own_end) (the rest of c and the next cell along the last
  // coordinate, contiguous in slot order) or in one of the `count` ranges (the forward rows of
  // the stencil, each 3 cells contiguous along the last coordinate; rows outside the grid are
  // left out). for_each_pair visits exactly these candidates.
  static constexpr int kForwardRows = D == 2 ? 1 : 4;
  struct ForwardStencil {
    Index own_end = 0;
    int count = 0;
    std::array<std::pair<Index, Index>, kForwardRows> ranges{};
  };
  ForwardStencil forward_stencil(std::size_t cell) const;

  // Blocks for a race-free parallel pair loop. Block (s, J) holds the cells whose first
  // coordinate is s and whose second is in [J B, (J + 1) B), B = rows_per_block >= 2 (in 3-D all
  // of the last coordinate): a contiguous range of cell indices, so of slots too. The forward
  // stencils of its cells reach only cells with first coordinate s or s + 1 and second
  // coordinate in [J B - 1, (J + 1) B], so two blocks of the same colour (s mod 2) + 2 (J mod 2)
  // never touch the same particle: the blocks of one colour may run concurrently, the 4 colours
  // one after another.
  static constexpr int kColours = 4;
  struct Block {
    std::size_t first_cell = 0, end_cell = 0;  ///< cells [first_cell, end_cell)
    Index first_slot = 0, end_slot = 0;        ///< their slots [first_slot, end_slot)
  };
  /// Replaces out with the non-empty blocks of one colour, in increasing cell order.
  void colour_blocks(int colour, Index rows_per_block, std::vector<Block>& out) const;

  /// Bytes held per particle (order, slot, cell, sorted positions; capacities) and for the
  /// per-cell offsets.
  std::size_t particle_bytes() const {
    return (order_.capacity() + slot_.capacity() + cell_.capacity()) * sizeof(Index) +
           xs_.capacity() * sizeof(Vec<D>);
  }
  std::size_t cell_bytes() const { return start_.capacity() * sizeof(Index); }

 private:
  static constexpr int kRows = D == 2 ? 3 : 9;  // 3^(D-1) rows of the stencil, see rows_
  static constexpr int kLast = D - 1;

  // Cell coordinates of position p, clamped into the grid; sets outside when p is not in the box.
  std::array<Index, D> coords_of(const Vec<D>& p, bool& outside) const;
  std::array<Index, D> coords_of_cell(std::size_t c) const;
  // Slots of the cells (row, k-1 .. k+1) along the last coordinate, clamped to the grid; row is
  // the linear index of the first cell of that row (last coordinate 0).
  std::pair<Index, Index> row_range(std::size_t row, Index k) const {
    const Index lo = k > 0 ? k - 1 : 0;
    const Index hi = k + 1 < n_[kLast] ? k + 1 : k;
    return {start_[row + lo], start_[row + hi + 1]};
  }
  // Linear index of the first cell of the row offset by rows_[r] from the cell at coordinates c,
  // or false when that row is outside the grid.
  bool row_start(const std::array<Index, D>& c, int r, std::size_t& row) const;

  double cell_size_;
  double inv_width_;  // 1 / (cell width used for indexing), see the constructor
  Vec<D> lower_, upper_;
  std::array<Index, D> n_{};
  std::array<std::size_t, D> stride_{};
  // Offsets of the leading D-1 coordinates of the stencil rows, the row (0, ..) in the middle:
  // rows after it are the forward half (first non-zero offset +1).
  std::array<std::array<int, D - 1>, kRows> rows_{};

  std::vector<Index> start_;   // cell_count() + 1 offsets into order_
  std::vector<Index> order_;   // slot -> particle
  std::vector<Index> slot_;    // particle -> slot
  std::vector<Index> cell_;    // particle -> cell
  std::vector<Vec<D>> xs_;     // positions in slot order [m]
  std::size_t outside_ = 0;

 public:
  /// Neighbours of an arbitrary point (ghost nodes, gauges): calls f(j, rpj, r) for every
  /// particle j with |rpj|^2 < radius^2, rpj = point - x_j [m], r = |rpj| [m]; signature
  /// f(Index j, const Vec<D>& rpj, double r). No particle is excluded (a particle at the point
  /// itself is visited with r = 0). The point need not lie in the box: it is clamped into the
  /// edge cells like a particle, which keeps the search exact. radius <= cell_size(). Const and
  /// thread-safe like for_each_neighbour.
  template <class F>
  void for_each_near(const Vec<D>& point, double radius, F&& f) const;
};

/// Permutes a particle field into cell order: field[k] <- field[order[k]]. scratch is a buffer
/// the caller keeps (swapped with field, so no allocation once both have the size).
template <class T>
void apply_order(const std::vector<std::uint32_t>& order, std::vector<T>& field,
                 std::vector<T>& scratch) {
  assert(field.size() == order.size());
  scratch.resize(field.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = field[order[k]];
  field.swap(scratch);
}

// ---------------------------------------------------------------------------------------------

template <int D>
bool CellList<D>::row_start(const std::array<Index, D>& c, int r, std::size_t& row) const {
  row = 0;
  for (int d = 0; d < kLast; ++d) {
    const long long cd = static_cast<long long>(c[d]) + rows_[r][d];
    if (cd < 0 || cd >= static_cast<long long>(n_[d])) return false;
    row += static_cast<std::size_t>(cd) * stride_[d];
  }
  return true;
}

template <int D>
template <class F>
void CellList<D>::for_each_neighbour(std::size_t i, double radius, F&& f) const {
  assert(i < size());
  assert(radius <= cell_size_);
  const double r2max = radius * radius;
  const Index a = slot_[i];
  const Vec<D> xa = xs_[a];
  const std::array<Index, D> c = coords_of_cell(cell_[i]);
  for (int r = 0; r < kRows; ++r) {
    std::size_t row;
    if (!row_start(c, r, row)) continue;
    const auto [b0, b1] = row_range(row, c[kLast]);
    for (Index b = b0; b < b1; ++b) {
      const Vec<D> rij = xa - xs_[b];
      const double r2 = rij.squaredNorm();
      if (r2 < r2max && b != a) f(order_[b], rij, std::sqrt(r2));
    }
  }
}

template <int D>
template <class F>
void CellList<D>::for_each_pair(double radius, F&& f) const {
  assert(radius <= cell_size_);
  const double r2max = radius * radius;
  constexpr int kMid = kRows / 2;   // the row of the cell itself
  constexpr int kForward = kRows - kMid - 1;
  const std::size_t ncells = cell_count();
  const Index nlast = n_[kLast];
  std::array<Index, D> c{};  // coordinates of cell `cell`, last one advanced by the inner loop
  for (std::size_t row0 = 0; row0 < ncells; row0 += nlast) {
    // Forward rows of this row of cells (those outside the grid are left out).
    std::array<std::size_t, kForward> fwd{};
    int nfwd = 0;
    for (int r = kMid + 1; r < kRows; ++r) {
      std::size_t row;
      if (row_start(c, r, row)) fwd[nfwd++] = row;
    }
    for (Index k = 0; k < nlast; ++k) {
      const std::size_t cell = row0 + k;
      const Index a0 = start_[cell], a1 = start_[cell + 1];
      if (a0 == a1) continue;
      // Own cell and the next one along the last coordinate: slots after a up to own_end.
      const Index own_end = start_[cell + (k + 1 < nlast ? 2 : 1)];
      std::array<std::pair<Index, Index>, kForward> ranges;
      for (int q = 0; q < nfwd; ++q) ranges[q] = row_range(fwd[q], k);
      for (Index a = a0; a < a1; ++a) {
        const Vec<D> xa = xs_[a];
        const Index ia = order_[a];
        for (Index b = a + 1; b < own_end; ++b) {
          const Vec<D> rij = xa - xs_[b];
          const double r2 = rij.squaredNorm();
          if (r2 < r2max) f(ia, order_[b], rij, std::sqrt(r2));
        }
        for (int q = 0; q < nfwd; ++q) {
          for (Index b = ranges[q].first; b < ranges[q].second; ++b) {
            const Vec<D> rij = xa - xs_[b];
            const double r2 = rij.squaredNorm();
            if (r2 < r2max) f(ia, order_[b], rij, std::sqrt(r2));
          }
        }
      }
    }
    // Next row: odometer over the leading coordinates.
    for (int d = kLast - 1; d >= 0; --d) {
      if (++c[d] < n_[d]) break;
      c[d] = 0;
    }
  }
}

template <int D>
template <class F>
void CellList<D>::for_each_near(const Vec<D>& point, double radius, F&& f) const {
  assert(radius <= cell_size_);
  const double r2max = radius * radius;
  bool outside = false;
  const std::array<Index, D> c = coords_of(point, outside);
  for (int r = 0; r < kRows; ++r) {
    std::size_t row;
    if (!row_start(c, r, row)) continue;
    const auto [b0, b1] = row_range(row, c[kLast]);
    for (Index b = b0; b < b1; ++b) {
      const Vec<D> rpj = point - xs_[b];
      const double r2 = rpj.squaredNorm();
      if (r2 < r2max) f(order_[b], rpj, std::sqrt(r2));
    }
  }
}

template <int D>
typename CellList<D>::ForwardStencil CellList<D>::forward_stencil(std::size_t cell) const {
  assert(cell < cell_count());
  constexpr int kMid = kRows / 2;
  static_assert(kRows - kMid - 1 == kForwardRows);
  const std::array<Index, D> c = coords_of_cell(cell);
  ForwardStencil fs;
  fs.own_end = start_[cell + (c[kLast] + 1 < n_[kLast] ? 2 : 1)];
  for (int r = kMid + 1; r < kRows; ++r) {
    std::size_t row;
    if (row_start(c, r, row)) fs.ranges[fs.count++] = row_range(row, c[kLast]);
  }
  return fs;
}

template <int D>
void CellList<D>::colour_blocks(int colour, Index rows_per_block, std::vector<Block>& out) const {
  assert(colour >= 0 && colour < kColours && rows_per_block >= 2);
  out.clear();
  const std::size_t row_cells = D == 3 ? n_[kLast] : 1;  // cells per value of the 2nd coordinate
  for (std::size_t s = static_cast<std::size_t>(colour / 2); s < n_[0]; s += 2) {
    const std::size_t slab = s * n_[1];
    for (std::size_t r0 = static_cast<std::size_t>(colour % 2) * rows_per_block; r0 < n_[1];
         r0 += 2 * rows_per_block) {
      const std::size_t r1 = std::min<std::size_t>(r0 + rows_per_block, n_[1]);
      Block b;
      b.first_cell = (slab + r0) * row_cells;
      b.end_cell = (slab + r1) * row_cells;
      b.first_slot = start_[b.first_cell];
      b.end_slot = start_[b.end_cell];
      if (b.first_slot != b.end_slot) out.push_back(b);
    }
  }
}

extern template class CellList<2>;
extern template class CellList<3>;

}  // namespace wavebroker::sph
