// Cell list: the neighbour sets and the pair set equal those of a brute-force O(N^2) search, with
// the same criterion (|x_i - x_j|^2 < radius^2, j != i), on seeded random points in 2-D and 3-D
// that include points on cell borders (exactly and one ulp off), on the domain faces, outside the
// box, duplicates and points at about the radius from another one.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "sph_client/sph/cell_list.hpp"

namespace wavebroker::sph {
namespace {

using Index = std::uint32_t;
using Pair = std::pair<Index, Index>;

template <int D>
struct Box {
  Vec<D> lower, upper;
  double cs;  // cell size [m]
};

// A box whose extents are not multiples of the cell size, away from the origin.
template <int D>
Box<D> test_box() {
  Box<D> b;
  b.cs = 0.1;
  if constexpr (D == 2) {
    b.lower = Vec<2>(-0.5, 0.2);
    b.upper = b.lower + Vec<2>(1.03, 0.63);
  } else {
    b.lower = Vec<3>(-0.5, 0.2, -0.1);
    b.upper = b.lower + Vec<3>(0.73, 0.47, 0.45);
  }
  return b;
}

template <int D>
std::vector<Vec<D>> random_points(const Box<D>& b, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto uniform = [&] {
    Vec<D> p;
    for (int d = 0; d < D; ++d) p[d] = b.lower[d] + u01(gen) * (b.upper[d] - b.lower[d]);
    return p;
  };
  std::vector<Vec<D>> x;
  x.reserve(n);
  while (x.size() < n) {
    const double kind = u01(gen);
    Vec<D> p = uniform();
    const int d = static_cast<int>(u01(gen) * D);
    if (kind < 0.5) {
      // uniform
    } else if (kind < 0.7) {
      // On a cell border, exactly or one ulp either side.
      const int k = static_cast<int>(u01(gen) * ((b.upper[d] - b.lower[d]) / b.cs + 1));
      p[d] = b.lower[d] + k * b.cs;
      const double s = u01(gen);
      if (s < 0.33) p[d] = std::nextafter(p[d], -1e9);
      if (s > 0.67) p[d] = std::nextafter(p[d], 1e9);
    } else if (kind < 0.8) {
      p[d] = u01(gen) < 0.5 ? b.lower[d] : b.upper[d];  // on a domain face
    } else if (kind < 0.85) {
      p[d] = u01(gen) < 0.5 ? b.lower[d] - 0.6 * b.cs * u01(gen)  // outside: clamped
                            : b.upper[d] + 3.0 * b.cs * u01(gen);
    } else if (kind < 0.88 && !x.empty()) {
      p = x[static_cast<std::size_t>(u01(gen) * x.size())];  // duplicate
    } else if (!x.empty()) {
      // At about a test radius (0.5 cs or cs) from an earlier point, in a random direction.
      Vec<D> dir;
      for (int e = 0; e < D; ++e) dir[e] = u01(gen) - 0.5;
      const double r = (u01(gen) < 0.5 ? 0.5 : 1.0) * b.cs * (1.0 + 1e-12 * (u01(gen) - 0.5));
      p = x[static_cast<std::size_t>(u01(gen) * x.size())] + r * dir.normalized();
    }
    x.push_back(p);
  }
  return x;
}

template <int D>
bool neighbours_bf(const std::vector<Vec<D>>& x, std::size_t i, std::size_t j, double radius) {
  const Vec<D> rij = x[i] - x[j];
  return i != j && rij.squaredNorm() < radius * radius;
}

template <int D>
std::vector<Index> brute_force_neighbours(const std::vector<Vec<D>>& x, std::size_t i,
                                          double radius) {
  std::vector<Index> out;
  for (std::size_t j = 0; j < x.size(); ++j) {
    if (neighbours_bf(x, i, j, radius)) out.push_back(static_cast<Index>(j));
  }
  return out;
}

template <int D>
std::vector<Index> listed_neighbours(const CellList<D>& cells, const std::vector<Vec<D>>& x,
                                     std::size_t i, double radius) {
  std::vector<Index> out;
  cells.for_each_neighbour(i, radius, [&](Index j, const Vec<D>& rij, double r) {
    EXPECT_EQ(rij, Vec<D>(x[i] - x[j]));
    EXPECT_EQ(r, rij.norm());
    out.push_back(j);
  });
  std::sort(out.begin(), out.end());
  return out;
}

// Every neighbour set and the pair set equal brute force; returns the number of pairs.
template <int D>
std::size_t expect_matches_brute_force(const CellList<D>& cells, const std::vector<Vec<D>>& x,
                                       double radius) {
  std::vector<Pair> expected_pairs;
  std::size_t directed = 0;
  int mismatches = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const std::vector<Index> expected = brute_force_neighbours(x, i, radius);
    for (Index j : expected) {
      if (i < j) expected_pairs.emplace_back(static_cast<Index>(i), j);
    }
    directed += expected.size();
    const std::vector<Index> got = listed_neighbours(cells, x, i, radius);
    if (got != expected && ++mismatches <= 3) {
      ADD_FAILURE() << "neighbours of particle " << i << " at (" << x[i].transpose()
                    << ") differ at radius " << radius << ": got " << got.size() << ", expected "
                    << expected.size();
    }
  }
  EXPECT_EQ(mismatches, 0);

  std::vector<Pair> pairs;
  cells.for_each_pair(radius, [&](Index i, Index j, const Vec<D>& rij, double r) {
    EXPECT_EQ(rij, Vec<D>(x[i] - x[j]));
    EXPECT_EQ(r, rij.norm());
    pairs.emplace_back(std::min(i, j), std::max(i, j));
  });
  EXPECT_EQ(2 * pairs.size(), directed);
  std::sort(pairs.begin(), pairs.end());
  EXPECT_EQ(std::adjacent_find(pairs.begin(), pairs.end()), pairs.end()) << "a pair came twice";
  EXPECT_EQ(pairs, expected_pairs);  // brute force lists them sorted already
  return pairs.size();
}

// order() is a permutation, sorted by cell in row-major order, stable within a cell, and every
// particle lies in (or is clamped into) the cell it is listed in.
template <int D>
void expect_sorted_by_cell(const CellList<D>& cells, const std::vector<Vec<D>>& x,
                           const Box<D>& b) {
  const std::vector<Index>& order = cells.order();
  ASSERT_EQ(order.size(), x.size());
  std::vector<Index> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<Index> iota(x.size());
  std::iota(iota.begin(), iota.end(), Index{0});
  EXPECT_EQ(sorted, iota);

  const auto& n = cells.cells_per_dim();
  std::size_t ncells = 1;
  for (int d = 0; d < D; ++d) {
    EXPECT_EQ(n[d], static_cast<Index>(std::max(1.0, std::ceil((b.upper[d] - b.lower[d]) / b.cs))));
    ncells *= n[d];
  }
  ASSERT_EQ(cells.cell_count(), ncells);
  EXPECT_EQ(cells.cell_begin(0), 0u);
  EXPECT_EQ(cells.cell_end(ncells - 1), x.size());
  const double tol = 1e-9 * b.cs;
  for (std::size_t c = 0; c < ncells; ++c) {
    if (c + 1 < ncells) {
      EXPECT_EQ(cells.cell_end(c), cells.cell_begin(c + 1));
    }
    std::size_t rest = c;
    std::array<std::size_t, D> k;
    for (int d = D - 1; d >= 0; --d) {
      k[d] = rest % n[d];
      rest /= n[d];
    }
    for (Index s = cells.cell_begin(c); s < cells.cell_end(c); ++s) {
      const Index p = order[s];
      EXPECT_EQ(cells.cell_of(p), c);
      if (s > cells.cell_begin(c)) {
        EXPECT_LT(order[s - 1], p) << "not stable within cell " << c;
      }
      if (!x[p].allFinite()) continue;
      for (int d = 0; d < D; ++d) {
        const double lo = b.lower[d] + k[d] * b.cs, hi = lo + b.cs;
        if (k[d] > 0) {
          EXPECT_GE(x[p][d], lo - tol) << "particle " << p << " cell " << c;
        }
        if (k[d] + 1 < n[d]) {
          EXPECT_LE(x[p][d], hi + tol) << "particle " << p << " cell " << c;
        }
      }
    }
  }
}

template <int D>
std::size_t count_outside(const std::vector<Vec<D>>& x, const Box<D>& b) {
  std::size_t out = 0;
  for (const Vec<D>& p : x) {
    bool in = true;
    for (int d = 0; d < D; ++d) in = in && p[d] >= b.lower[d] && p[d] <= b.upper[d];
    out += in ? 0 : 1;
  }
  return out;
}

template <class T>
class CellListTest : public ::testing::Test {};
using Dims = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>>;
TYPED_TEST_SUITE(CellListTest, Dims);

TYPED_TEST(CellListTest, MatchesBruteForceForSeveralRadii) {
  constexpr int D = TypeParam::value;
  const Box<D> b = test_box<D>();
  for (std::uint64_t seed : {1u, 2u}) {
    const std::vector<Vec<D>> x = random_points(b, D == 2 ? 1200 : 1000, seed);
    CellList<D> cells(b.cs, b.lower, b.upper);
    cells.build(x);
    EXPECT_EQ(cells.size(), x.size());
    EXPECT_EQ(cells.outside_count(), count_outside(x, b));
    EXPECT_GT(cells.outside_count(), 0u);
    expect_sorted_by_cell(cells, x, b);
    for (double radius : {0.05 * b.cs, 0.3 * b.cs, 0.5 * b.cs, 0.77 * b.cs, b.cs}) {
      SCOPED_TRACE(testing::Message() << "seed " << seed << " radius " << radius);
      const std::size_t pairs = expect_matches_brute_force(cells, x, radius);
      EXPECT_GT(pairs, 0u);
    }
  }
}

TYPED_TEST(CellListTest, RebuildAfterMovingGivesTheNewSetsWithoutAllocating) {
  constexpr int D = TypeParam::value;
  const Box<D> b = test_box<D>();
  std::vector<Vec<D>> x = random_points(b, 800, 7);
  CellList<D> cells(b.cs, b.lower, b.upper);
  cells.build(x);
  const Index* order_data = cells.order().data();
  const std::size_t pairs_before = expect_matches_brute_force(cells, x, b.cs);

  std::mt19937_64 gen(8);
  std::uniform_real_distribution<double> step(-0.7 * b.cs, 0.7 * b.cs);
  for (Vec<D>& p : x) {
    for (int d = 0; d < D; ++d) p[d] += step(gen);
  }
  cells.build(x);
  EXPECT_EQ(cells.order().data(), order_data) << "rebuild of the same size reallocated";
  EXPECT_EQ(cells.outside_count(), count_outside(x, b));
  expect_sorted_by_cell(cells, x, b);
  EXPECT_NE(expect_matches_brute_force(cells, x, b.cs), pairs_before);
  expect_matches_brute_force(cells, x, 0.4 * b.cs);

  x.resize(500);  // fewer particles: still no allocation
  cells.build(x);
  EXPECT_EQ(cells.order().data(), order_data);
  expect_matches_brute_force(cells, x, 0.9 * b.cs);
}

TYPED_TEST(CellListTest, EmptySetAndSingleParticle) {
  constexpr int D = TypeParam::value;
  const Box<D> b = test_box<D>();
  CellList<D> cells(b.cs, b.lower, b.upper);
  cells.build({});
  EXPECT_EQ(cells.size(), 0u);
  EXPECT_TRUE(cells.order().empty());
  for (std::size_t c = 0; c < cells.cell_count(); ++c) {
    EXPECT_EQ(cells.cell_begin(c), 0u);
    EXPECT_EQ(cells.cell_end(c), 0u);
  }
  int calls = 0;
  cells.for_each_pair(b.cs, [&](Index, Index, const Vec<D>&, double) { ++calls; });
  EXPECT_EQ(calls, 0);

  const std::vector<Vec<D>> one{0.5 * (b.lower + b.upper)};
  cells.build(one);
  EXPECT_EQ(cells.order(), std::vector<Index>{0});
  cells.for_each_pair(b.cs, [&](Index, Index, const Vec<D>&, double) { ++calls; });
  cells.for_each_neighbour(0, b.cs, [&](Index, const Vec<D>&, double) { ++calls; });
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(cells.outside_count(), 0u);
}

TYPED_TEST(CellListTest, TinyGridsOfOneAndTwoCellsPerSide) {
  // Stencil rows clipped at both ends of every coordinate at once.
  constexpr int D = TypeParam::value;
  for (double extent : {0.0, 0.05, 0.1, 0.15, 0.25}) {
    Box<D> b;
    b.cs = 0.1;
    b.lower = Vec<D>::Constant(1.0);
    b.upper = b.lower + Vec<D>::Constant(extent);
    b.upper[0] += 0.1;  // at least one cell, and a flat box in the other coordinates
    SCOPED_TRACE(testing::Message() << "extent " << extent);
    const std::vector<Vec<D>> x = random_points(b, 150, 11);
    CellList<D> cells(b.cs, b.lower, b.upper);
    cells.build(x);
    EXPECT_EQ(cells.outside_count(), count_outside(x, b));
    expect_matches_brute_force(cells, x, b.cs);
    expect_matches_brute_force(cells, x, 0.35 * b.cs);
  }
}

TYPED_TEST(CellListTest, NonFinitePositionsAreOutsideAndHaveNoNeighbours) {
  constexpr int D = TypeParam::value;
  const Box<D> b = test_box<D>();
  std::vector<Vec<D>> x = random_points(b, 200, 5);
  x[3][0] = std::numeric_limits<double>::quiet_NaN();
  x[9][D - 1] = std::numeric_limits<double>::infinity();
  x[10][0] = -std::numeric_limits<double>::infinity();
  CellList<D> cells(b.cs, b.lower, b.upper);
  cells.build(x);
  EXPECT_EQ(cells.outside_count(), count_outside(x, b));
  int calls = 0;
  for (std::size_t i : {3u, 9u, 10u}) {
    cells.for_each_neighbour(i, b.cs, [&](Index, const Vec<D>&, double) { ++calls; });
  }
  EXPECT_EQ(calls, 0);
  expect_matches_brute_force(cells, x, 0.6 * b.cs);
}

TYPED_TEST(CellListTest, ReorderingTheFieldsAndAdoptingTheSortedOrder) {
  constexpr int D = TypeParam::value;
  const Box<D> b = test_box<D>();
  std::vector<Vec<D>> x = random_points(b, 600, 21);
  std::vector<Index> id(x.size());
  std::iota(id.begin(), id.end(), Index{0});
  CellList<D> cells(b.cs, b.lower, b.upper);
  cells.build(x);
  const std::vector<Index> order = cells.order();
  const std::vector<Vec<D>> x_old = x;
  std::vector<Vec<D>> xs;
  std::vector<Index> ids;
  apply_order(cells.order(), x, xs);
  apply_order(cells.order(), id, ids);
  for (std::size_t k = 0; k < x.size(); ++k) {
    EXPECT_EQ(id[k], order[k]);
    EXPECT_EQ(x[k], x_old[order[k]]);
  }
  cells.adopt_sorted_order();
  for (std::size_t k = 0; k < x.size(); ++k) EXPECT_EQ(cells.order()[k], k);
  expect_sorted_by_cell(cells, x, b);
  expect_matches_brute_force(cells, x, 0.8 * b.cs);

  // Building from the reordered positions finds them already sorted (the sort is stable).
  CellList<D> fresh(b.cs, b.lower, b.upper);
  fresh.build(x);
  EXPECT_EQ(fresh.order(), cells.order());
}

TYPED_TEST(CellListTest, ConcurrentNeighbourQueriesAgreeWithSerialOnes) {
  constexpr int D = TypeParam::value;
  const Box<D> b = test_box<D>();
  const std::vector<Vec<D>> x = random_points(b, 1000, 31);
  CellList<D> cells(b.cs, b.lower, b.upper);
  cells.build(x);
  auto sums = [&](std::size_t first, std::size_t step, std::vector<double>& out) {
    for (std::size_t i = first; i < x.size(); i += step) {
      double s = 0.0;
      cells.for_each_neighbour(i, b.cs, [&](Index j, const Vec<D>&, double r) { s += r * j; });
      out[i] = s;
    }
  };
  std::vector<double> serial(x.size()), parallel(x.size());
  sums(0, 1, serial);
  std::thread t0(sums, 0, 2, std::ref(parallel));
  std::thread t1(sums, 1, 2, std::ref(parallel));
  t0.join();
  t1.join();
  EXPECT_EQ(parallel, serial);
}

// The forward stencils of all cells, walked from every slot, give every brute-force pair once;
// the blocks of the four colours cover every non-empty cell once, and the particles the pairs of
// two blocks of the same colour touch are disjoint (what makes compute_rates race-free).
template <int D>
void expect_stencil_and_colours(const CellList<D>& cells, const std::vector<Vec<D>>& x,
                                double radius, Index rows_per_block) {
  using Block = typename CellList<D>::Block;
  const auto& order = cells.order();
  const auto& xs = cells.sorted_positions();
  ASSERT_EQ(xs.size(), x.size());
  for (std::size_t k = 0; k < x.size(); ++k) ASSERT_EQ(xs[k], x[order[k]]);
  std::vector<Pair> got, expected;
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      if (neighbours_bf(x, i, j, radius)) expected.emplace_back(Index(i), Index(j));
    }
  }
  // Which block (colour, index) touches which slot; -1: none yet.
  std::vector<std::vector<int>> touched(CellList<D>::kColours, std::vector<int>(x.size(), -1));
  std::vector<int> cell_seen(cells.cell_count(), 0);
  std::vector<Block> blocks;
  for (int colour = 0; colour < CellList<D>::kColours; ++colour) {
    cells.colour_blocks(colour, rows_per_block, blocks);
    for (std::size_t t = 0; t < blocks.size(); ++t) {
      const Block& bl = blocks[t];
      EXPECT_LT(bl.first_slot, bl.end_slot);
      EXPECT_EQ(bl.first_slot, cells.cell_begin(bl.first_cell));
      EXPECT_EQ(bl.end_slot, cells.cell_begin(bl.end_cell));
      auto touch = [&](Index slot) {
        int& owner = touched[colour][slot];
        EXPECT_TRUE(owner == -1 || owner == static_cast<int>(t))
            << "colour " << colour << ": blocks " << owner << " and " << t << " share slot "
            << slot;
        owner = static_cast<int>(t);
      };
      for (std::size_t c = bl.first_cell; c < bl.end_cell; ++c) {
        ++cell_seen[c];
        const auto fs = cells.forward_stencil(c);
        for (Index a = cells.cell_begin(c); a < cells.cell_end(c); ++a) {
          touch(a);
          auto candidate = [&](Index b) {
            touch(b);
            if ((xs[a] - xs[b]).squaredNorm() < radius * radius) {
              got.emplace_back(std::min(order[a], order[b]), std::max(order[a], order[b]));
            }
          };
          for (Index b = a + 1; b < fs.own_end; ++b) candidate(b);
          for (int q = 0; q < fs.count; ++q) {
            for (Index b = fs.ranges[q].first; b < fs.ranges[q].second; ++b) candidate(b);
          }
        }
      }
    }
  }
  for (std::size_t c = 0; c < cells.cell_count(); ++c) {
    // Every non-empty cell in exactly one block; an empty one in at most one.
    if (cells.cell_begin(c) != cells.cell_end(c)) {
      EXPECT_EQ(cell_seen[c], 1) << "cell " << c;
    } else {
      EXPECT_LE(cell_seen[c], 1) << "cell " << c;
    }
  }
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, expected);
}

TYPED_TEST(CellListTest, ForwardStencilsAndColouredBlocksGiveEveryPairOnceWithoutOverlap) {
  constexpr int D = TypeParam::value;
  const Box<D> b = test_box<D>();
  const std::vector<Vec<D>> x = random_points(b, D == 2 ? 1200 : 1000, 41);
  CellList<D> cells(b.cs, b.lower, b.upper);
  cells.build(x);
  for (Index rows : {2u, 3u, 4u, 100u}) {
    SCOPED_TRACE(testing::Message() << "rows per block " << rows);
    expect_stencil_and_colours(cells, x, b.cs, rows);
    expect_stencil_and_colours(cells, x, 0.45 * b.cs, rows);
  }
  // Tiny grids: one and two cells along some coordinates.
  for (double extent : {0.0, 0.15}) {
    Box<D> t;
    t.cs = 0.1;
    t.lower = Vec<D>::Constant(1.0);
    t.upper = t.lower + Vec<D>::Constant(extent);
    t.upper[0] += 0.1;
    const std::vector<Vec<D>> y = random_points(t, 150, 43);
    CellList<D> small(t.cs, t.lower, t.upper);
    small.build(y);
    expect_stencil_and_colours(small, y, t.cs, 2);
  }
}

TYPED_TEST(CellListTest, MemoryAccountingCoversTheArrays) {
  constexpr int D = TypeParam::value;
  const Box<D> b = test_box<D>();
  const std::vector<Vec<D>> x = random_points(b, 500, 51);
  CellList<D> cells(b.cs, b.lower, b.upper);
  cells.build(x);
  EXPECT_GE(cells.particle_bytes(), x.size() * (3 * sizeof(Index) + sizeof(Vec<D>)));
  EXPECT_GE(cells.cell_bytes(), (cells.cell_count() + 1) * sizeof(Index));
}

TEST(CellList, RejectsBadGrids) {
  const Vec<2> lo(0.0, 0.0), hi(1.0, 0.5);
  EXPECT_THROW(CellList<2>(0.0, lo, hi), InputError);
  EXPECT_THROW(CellList<2>(-0.1, lo, hi), InputError);
  EXPECT_THROW(CellList<2>(std::numeric_limits<double>::quiet_NaN(), lo, hi), InputError);
  EXPECT_THROW(CellList<2>(0.1, hi, lo), InputError);
  EXPECT_THROW(CellList<2>(0.1, lo, Vec<2>(1.0, std::numeric_limits<double>::infinity())),
               InputError);
  EXPECT_THROW(CellList<3>(1e-5, Vec<3>::Zero(), Vec<3>::Ones()), InputError);  // 1e15 cells
  EXPECT_NO_THROW(CellList<2>(0.1, lo, lo));  // a point: one cell
}

}  // namespace
}  // namespace wavebroker::sph
