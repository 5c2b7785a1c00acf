// 2-D dam break speed benchmark against the DualSPHysics anchor (issue: SPH core, "Speed").
//
// Geometry of DualSPHysics' CaseDambreakVal2D (examples/main/01_DamBreak), particle for particle
// as GenCase lays it out at dp = 0.01 m: a water column 1 m wide and 2 m high at the left wall of a
// 4 m wide, 3 m high open tank. GenCase draws the fluid box first and the boundary faces over it,
// so the fluid sits at (i dp, k dp), i = 1..100, k = 1..200 (20,000 particles) and ONE layer of
// dynamic boundary particles on the wall lines: bottom (i dp, 0), i = 0..400 (401), left and right
// (0 or 4 m, k dp), k = 1..300 (2 x 300): 1,001 walls, 21,001 particles in all, as GenCase reports.
// A second geometry, for reference, is our own tank fill (lattice_fill.hpp) with the default
// ceil(2h/dp) wall layers and a 2.5 m high tank (the rows this benchmark printed before).
//
// Physics as the anchor: Verlet (VerletSteps 40) or Symplectic, h/dp = 1.414 (coefh = 1) or 2
// (the paper), alpha = 0.02, Fourtakas delta-SPH (DensityDT 2) with delta = 0.1, c0 = 20 sqrt(g H)
// with H = 2 m, CFL 0.2. Timed over `steps` steps after `warm-up` steps (the first Verlet step is
// an Euler step, the first evaluations grow the buffers).
//
// Anchor (shared/notes/dualsphysics.md section 6, DualSPHysics 5.4 CPU on this 2-core machine,
// Verlet, h/dp = 1.414): 1 thread 57.3 steps/s = 1.20 M particle-steps/s. For 2 threads the issue
// quotes 2.5 M (119 steps/s); the note's own table records 81.9 steps/s = 1.72 M over 0.5 s of
// simulated time. Both ratios are printed.
//
// Memory per particle: bytes of every per-particle array of a run, over the particle count:
// Particles (the 7 field vectors, elements in use: size x element size; the capacity is larger
// until the first reordering when the particles were added one by one), the cell list (order,
// slot, cell, sorted positions: capacity, resized exactly; the per-cell offsets are printed
// separately), the interaction workspace (sorted copies and per-slot sums and the block lists,
// InteractionWorkspace::memory_bytes: capacity) and the integrator state, which the Solver does
// not expose: that part is counted from the members integrators.hpp declares (Verlet: rates +
// v^{n-1} + rho^{n-1}; Symplectic: two rates + x^n, v^n, rho^n), not measured. Not counted: the
// solver's scratch Particles (empty: the integrators step the solver's own particles) and
// allocator overhead.
//
// Usage: bench_dambreak [steps=300] [warmup=10] [all|anchor|collapse] [threads]
//   anchor: only the Verlet 1.414 rows; collapse: only those, each timed from the warm-up to
//   0.2 s of simulated time (about 6,000 steps, as the anchor's 1-thread run) instead of `steps`;
//   threads: only that thread count (default 1 and 2)

#include "sph_client/sph/parallel.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

#include "sph_client/sph/cell_list.hpp"
#include "sph_client/sph/interaction.hpp"
#include "sph_client/sph/lattice_fill.hpp"
#include "sph_client/sph/solver.hpp"

namespace {

using namespace wavebroker::sph;

constexpr double kDp = 0.01, kG = 9.81, kColumnW = 1.0, kColumnH = 2.0;
constexpr double kTankW = 4.0, kTankH = 3.0;
// DualSPHysics anchor, particle-steps/s (see the header).
constexpr double kAnchor1 = 1.2e6, kAnchor2Issue = 2.5e6, kAnchor2Note = 1.72e6;

enum class Geometry { gencase_one_layer, tank_fill_default_layers };

// DualSPHysics' lattice: fluid (i dp, k dp), walls on the lines x = 0, x = 4 m, z = 0.
Particles<2> gencase_dambreak(const TaitEos& eos) {
  Particles<2> P;
  const double m = eos.rho0 * kDp * kDp;
  const int nx = static_cast<int>(kColumnW / kDp + 0.5);
  const int nz = static_cast<int>(kColumnH / kDp + 0.5);
  for (int i = 1; i <= nx; ++i) {
    for (int k = 1; k <= nz; ++k) {
      const Vec<2> x(i * kDp, k * kDp);
      const double rho = hydrostatic_density(eos, kG, kColumnH - x.y());
      P.add(x, Vec<2>::Zero(), rho, m, ParticleKind::fluid);
    }
  }
  auto wall = [&](const Vec<2>& x) {
    const double depth = std::max(0.0, kColumnH - x.y());
    P.add(x, Vec<2>::Zero(), hydrostatic_density(eos, kG, depth), m, ParticleKind::wall);
  };
  const int nb = static_cast<int>(kTankW / kDp + 0.5), ns = static_cast<int>(kTankH / kDp + 0.5);
  for (int i = 0; i <= nb; ++i) wall(Vec<2>(i * kDp, 0.0));
  for (int k = 1; k <= ns; ++k) {
    wall(Vec<2>(0.0, k * kDp));
    wall(Vec<2>(kTankW, k * kDp));
  }
  return P;
}

// Our tank fill with ceil(2h/dp) layers (cell-centred lattice, walls from dp/2 outside the box).
Particles<2> filled_dambreak(double h, const TaitEos& eos) {
  TankSpec<2> t;
  t.dp = kDp;
  t.lower = Vec<2>(0.0, 0.0);
  t.upper = Vec<2>(kTankW, 2.5);
  t.water_level = kDp;  // one row; dropped below, only the walls are kept
  t.layers = wall_layers_for(h, kDp);
  t.g = kG;
  t.eos = eos;
  const TankFill<2> tank = fill_tank(t);
  Particles<2> P;
  const double m = eos.rho0 * kDp * kDp;
  for (int i = 0; i < static_cast<int>(kColumnW / kDp + 0.5); ++i) {
    for (int j = 0; j < static_cast<int>(kColumnH / kDp + 0.5); ++j) {
      const Vec<2> x((i + 0.5) * kDp, (j + 0.5) * kDp);
      const double rho = hydrostatic_density(eos, kG, kColumnH - x.y());
      P.add(x, Vec<2>::Zero(), rho, m, ParticleKind::fluid);
    }
  }
  const auto& W = tank.particles;
  for (std::size_t k = 0; k < W.size(); ++k) {
    if (W.kind[k] == ParticleKind::wall) P.add(W.pos[k], W.vel[k], W.rho[k], W.mass[k], W.kind[k]);
  }
  return P;
}

template <class V>
std::size_t bytes(const V& v) {  // elements in use (capacity can be larger after push_back)
  return v.size() * sizeof(typename V::value_type);
}

struct Result {
  std::size_t fluid = 0, total = 0;
  int timed_steps = 0;
  double steps_per_s = 0, particle_steps = 0, pairs_per_s = 0;
  double bytes_particles = 0, bytes_cells = 0, bytes_workspace = 0, bytes_integrator = 0;
  std::size_t cell_offsets_bytes = 0;
};

// Times `steps` steps after `warmup`, or, with t_end > 0, the steps from the warm-up to t_end [s].
Result run(Geometry geo, double h_over_dp, bool symplectic, int threads, int steps, int warmup,
           double t_end) {
  set_thread_count(threads);
  TaitEos eos;
  eos.c0 = 20.0 * std::sqrt(kG * kColumnH);  // coefsound 20 (DualSPHysics' default)
  SolverConfig<2> cfg;
  cfg.interaction.eos = eos;
  cfg.interaction.h = h_over_dp * kDp;
  cfg.interaction.viscosity.alpha = 0.02;
  cfg.interaction.delta_sph.delta = 0.1;
  cfg.interaction.delta_sph.form = DeltaSph::Form::fourtakas;
  cfg.interaction.gravity = Vec<2>(0.0, -kG);
  cfg.scheme = symplectic ? SolverConfig<2>::Scheme::symplectic : SolverConfig<2>::Scheme::verlet;
  const double margin = 0.2;
  cfg.domain_lower = Vec<2>(-margin, -margin);
  cfg.domain_upper = Vec<2>(kTankW + margin, kTankH + margin);
  Particles<2> P0 = geo == Geometry::gencase_one_layer ? gencase_dambreak(eos)
                                                       : filled_dambreak(cfg.interaction.h, eos);
  Solver<2> s(std::move(P0), cfg);
  for (int k = 0; k < warmup; ++k) s.step();
  const auto evals0 = s.rate_evaluations();
  const auto t0 = std::chrono::steady_clock::now();
  if (t_end > 0.0) {
    steps = 0;
    for (; s.time() < t_end; ++steps) s.step();
  } else {
    for (int k = 0; k < steps; ++k) s.step();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto evals = s.rate_evaluations() - evals0;
  // Neighbour interactions per evaluation, counted once on the final state; each pair counts
  // twice (a's and b's side), as DualSPHysics counts interactions (compute_rates evaluates
  // it once).
  const auto& P = s.particles();
  CellList<2> cells(2.0 * cfg.interaction.h, cfg.domain_lower, cfg.domain_upper);
  cells.build(P.pos);
  std::size_t pairs = 0;
  cells.for_each_pair(2.0 * cfg.interaction.h,
                      [&](std::size_t, std::size_t, const Vec<2>&, double) { ++pairs; });
  Result r;
  for (auto k : P.kind) r.fluid += k == ParticleKind::fluid;
  r.total = P.size();
  r.timed_steps = steps;
  r.steps_per_s = steps / wall;
  r.particle_steps = r.steps_per_s * static_cast<double>(r.total);
  r.pairs_per_s = 2.0 * static_cast<double>(pairs) * static_cast<double>(evals) / wall;

  const double n = static_cast<double>(r.total);
  r.bytes_particles = static_cast<double>(bytes(P.pos) + bytes(P.vel) + bytes(P.rho) + bytes(P.p) +
                                          bytes(P.mass) + bytes(P.kind) + bytes(P.ghost)) / n;
  r.bytes_cells = static_cast<double>(cells.particle_bytes()) / n;  // same layout as the solver's
  r.cell_offsets_bytes = cells.cell_bytes();
  r.bytes_workspace = static_cast<double>(thread_workspace<2>().memory_bytes()) / n;
  constexpr std::size_t kRates = sizeof(Vec<2>) + sizeof(double);  // acc, drho
  r.bytes_integrator = static_cast<double>(
      symplectic ? 2 * kRates + 2 * sizeof(Vec<2>) + sizeof(double)  // rates n, n+1/2; x, v, rho
                 : kRates + sizeof(Vec<2>) + sizeof(double));        // rates; v^{n-1}, rho^{n-1}
  return r;
}

std::string ratio(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2fx", x);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 300;
  const int warmup = argc > 2 ? std::atoi(argv[2]) : 10;
  const std::string mode = argc > 3 ? argv[3] : "all";
  const bool collapse = mode == "collapse";
  const bool anchor_only = mode == "anchor" || collapse;
  const double t_end = collapse ? 0.2 : 0.0;
  const int only_threads = argc > 4 ? std::atoi(argv[4]) : 0;
  if (collapse) {
    std::printf("# 2-D dam break, dp = 0.01 m (timed from %d warm-up steps to t = %.2f s)\n\n",
                warmup, t_end);
  } else {
    std::printf("# 2-D dam break, dp = 0.01 m (%d steps timed after %d warm-up steps)\n\n",
                steps, warmup);
  }
  std::printf(
      "| geometry | scheme | h/dp | threads | fluid | all particles | timed steps | steps/s | "
      "particle-steps/s | interactions/s | vs DualSPHysics (1.2 M / 2.5 M) | "
      "vs note's 2-thread run (1.72 M) |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  Result mem_verlet, mem_symplectic;
  struct Row {
    Geometry geo;
    bool symplectic;
    double hdp;
  };
  const Row rows[] = {
      {Geometry::gencase_one_layer, false, 1.414}, {Geometry::gencase_one_layer, false, 2.0},
      {Geometry::gencase_one_layer, true, 1.414},  {Geometry::gencase_one_layer, true, 2.0},
      {Geometry::tank_fill_default_layers, false, 1.414},
  };
  for (const Row& row : rows) {
    const bool gencase = row.geo == Geometry::gencase_one_layer;
    if (anchor_only && (row.symplectic || row.hdp > 1.5 || !gencase)) continue;
    for (int threads : {1, 2}) {
      if (only_threads > 0 && threads != only_threads) continue;
      const Result r = run(row.geo, row.hdp, row.symplectic, threads, steps, warmup, t_end);
      const bool anchored = !row.symplectic && row.hdp < 1.5 && gencase;
      const double anchor = threads == 1 ? kAnchor1 : kAnchor2Issue;
      std::printf("| %s | %s | %.3f | %d | %zu | %zu | %d | %.1f | %.2f M | %.1f M | %s | %s |\n",
                  gencase ? "GenCase, 1 layer" : "tank fill, ceil(2h/dp) layers",
                  row.symplectic ? "symplectic" : "verlet", row.hdp, threads, r.fluid, r.total,
                  r.timed_steps, r.steps_per_s, r.particle_steps / 1e6, r.pairs_per_s / 1e6,
                  anchored ? ratio(r.particle_steps / anchor).c_str() : "-",
                  anchored && threads == 2 ? ratio(r.particle_steps / kAnchor2Note).c_str() : "-");
      std::fflush(stdout);
      if (gencase && row.hdp < 1.5) {
        (row.symplectic ? mem_symplectic : mem_verlet) = r;
      }
    }
  }
  std::printf("\nMemory per particle (h/dp = 1.414, 21,001 particles) [bytes]:\n\n");
  std::printf(
      "| scheme | Particles | cell list | interaction workspace | integrator (declared) | total "
      "|\n");
  std::printf("|---|---:|---:|---:|---:|---:|\n");
  for (bool symplectic : {false, true}) {
    const Result& r = symplectic ? mem_symplectic : mem_verlet;
    std::printf("| %s | %.0f | %.0f | %.0f | %.0f | %.0f |\n", symplectic ? "symplectic" : "verlet",
                r.bytes_particles, r.bytes_cells, r.bytes_workspace, r.bytes_integrator,
                r.bytes_particles + r.bytes_cells + r.bytes_workspace + r.bytes_integrator);
  }
  std::printf("\nplus the cell list's per-cell offsets: %zu bytes for the whole grid.\n",
              mem_verlet.cell_offsets_bytes);
  return 0;
}
