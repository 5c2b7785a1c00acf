// Google Benchmark of the cell-list neighbour search on the paper's kind of 2-D case: a lattice of
// 20,000 particles (200 x 100) at dp = 0.01 m, searched at radius 2h with cells of 2h, for
// h/dp = 2 (the paper, h = 0.02 m) and h/dp = 1.414 (DualSPHysics' coefh = 1, h = 0.01414 m).
// The argument is 1000 h/dp. The pair callback does what a force loop does with a pair: it adds
// into two per-particle arrays of the caller. One thread: build() would otherwise compute the
// particles' cells on all OpenMP threads.

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "sph_client/sph/cell_list.hpp"
#include "sph_client/sph/parallel.hpp"

namespace {

using wavebroker::sph::CellList;
using wavebroker::sph::Vec;

const bool kOneThread = [] {
  wavebroker::sph::set_thread_count(1);
  return true;
}();

constexpr double kDp = 0.01;  // particle spacing [m]
constexpr int kNx = 200, kNz = 100;

std::vector<Vec<2>> lattice(bool shuffled) {
  std::vector<Vec<2>> x;
  x.reserve(kNx * kNz);
  for (int i = 0; i < kNx; ++i) {
    for (int k = 0; k < kNz; ++k) x.emplace_back((i + 0.5) * kDp, (k + 0.5) * kDp);
  }
  if (shuffled) std::shuffle(x.begin(), x.end(), std::mt19937_64(42));
  return x;
}

double radius_of(const benchmark::State& state) {
  const double h = 1e-3 * static_cast<double>(state.range(0)) * kDp;  // [m]
  return 2.0 * h;
}

CellList<2> make_list(double radius) {
  return CellList<2>(radius, Vec<2>(0.0, 0.0), Vec<2>(kNx * kDp, kNz * kDp));
}

void BM_Build(benchmark::State& state) {
  const std::vector<Vec<2>> x = lattice(false);
  CellList<2> cells = make_list(radius_of(state));
  for (auto _ : state) {
    cells.build(x);
    benchmark::DoNotOptimize(cells.order().data());
  }
  state.counters["particles/s"] = benchmark::Counter(
      static_cast<double>(x.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Build)->Arg(2000)->Arg(1414);

// Build + for_each_pair, as in one force evaluation. shuffled: the caller's arrays in random
// order (what apply_order / adopt_sorted_order avoid).
void pair_loop(benchmark::State& state, bool shuffled) {
  const double radius = radius_of(state);
  const std::vector<Vec<2>> x = lattice(shuffled);
  CellList<2> cells = make_list(radius);
  std::vector<double> acc(x.size(), 0.0);
  std::size_t pairs = 0;
  for (auto _ : state) {
    cells.build(x);
    pairs = 0;
    cells.for_each_pair(radius, [&](std::uint32_t i, std::uint32_t j, const Vec<2>&, double r) {
      acc[i] += r;
      acc[j] += r;
      ++pairs;
    });
    benchmark::DoNotOptimize(acc.data());
    benchmark::ClobberMemory();
  }
  state.counters["pairs"] = static_cast<double>(pairs);
  state.counters["pairs/s"] = benchmark::Counter(static_cast<double>(pairs),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}

void BM_BuildAndForEachPair(benchmark::State& state) { pair_loop(state, false); }
BENCHMARK(BM_BuildAndForEachPair)->Arg(2000)->Arg(1414);

void BM_BuildAndForEachPairShuffled(benchmark::State& state) { pair_loop(state, true); }
BENCHMARK(BM_BuildAndForEachPairShuffled)->Arg(2000)->Arg(1414);

// The pair loop alone, over a list built once.
void BM_ForEachPair(benchmark::State& state) {
  const double radius = radius_of(state);
  const std::vector<Vec<2>> x = lattice(false);
  CellList<2> cells = make_list(radius);
  cells.build(x);
  std::vector<double> acc(x.size(), 0.0);
  std::size_t pairs = 0;
  for (auto _ : state) {
    pairs = 0;
    cells.for_each_pair(radius, [&](std::uint32_t i, std::uint32_t j, const Vec<2>&, double r) {
      acc[i] += r;
      acc[j] += r;
      ++pairs;
    });
    benchmark::DoNotOptimize(acc.data());
    benchmark::ClobberMemory();
  }
  state.counters["pairs/s"] = benchmark::Counter(static_cast<double>(pairs),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ForEachPair)->Arg(2000)->Arg(1414);

// The per-particle full-stencil search (what a parallel loop over i would call); each pair is
// seen twice, the counter gives unordered pairs per second for comparison with the pair loop.
void BM_ForEachNeighbour(benchmark::State& state) {
  const double radius = radius_of(state);
  const std::vector<Vec<2>> x = lattice(false);
  CellList<2> cells = make_list(radius);
  cells.build(x);
  std::vector<double> acc(x.size(), 0.0);
  std::size_t visits = 0;
  for (auto _ : state) {
    visits = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      double s = 0.0;
      cells.for_each_neighbour(i, radius, [&](std::uint32_t, const Vec<2>&, double r) {
        s += r;
        ++visits;
      });
      acc[i] = s;
    }
    benchmark::DoNotOptimize(acc.data());
    benchmark::ClobberMemory();
  }
  state.counters["pairs/s"] = benchmark::Counter(0.5 * static_cast<double>(visits),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ForEachNeighbour)->Arg(2000)->Arg(1414);

}  // namespace

BENCHMARK_MAIN();
