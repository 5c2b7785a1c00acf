// The pair loop alone (cells.build + update_pressure + compute_rates, one rate evaluation) on
// the dam break's 21,001-particle lattice (bench_dambreak's geometry, its physics, the fluid
// given small velocities and density perturbations): milliseconds per evaluation, the median of
// `reps` batches of 100 evaluations after 10 warm-up ones.
// Usage: bench_pair_loop [threads=1] [reps=5]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "sph_client/sph/cell_list.hpp"
#include "sph_client/sph/interaction.hpp"
#include "sph_client/sph/parallel.hpp"
#include "sph_client/sph/tait_eos.hpp"

using namespace wavebroker::sph;

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 1;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 5;
  set_thread_count(threads);
  const double dp = 0.01, g = 9.81;
  TaitEos eos;
  eos.c0 = 20.0 * std::sqrt(g * 2.0);
  Particles<2> P;
  const double m = eos.rho0 * dp * dp;
  for (int i = 1; i <= 100; ++i) {
    for (int k = 1; k <= 200; ++k) {
      P.add(Vec<2>(i * dp, k * dp), Vec<2>(0.01 * ((7 * i + k) % 5), 0.0),
            1000.0 + 0.01 * ((i + k) % 7), m, ParticleKind::fluid);
    }
  }
  for (int i = 0; i <= 400; ++i) P.add(Vec<2>(i * dp, 0.0), Vec<2>::Zero(), 1000.0, m, ParticleKind::wall);
  for (int k = 1; k <= 300; ++k) {
    P.add(Vec<2>(0.0, k * dp), Vec<2>::Zero(), 1000.0, m, ParticleKind::wall);
    P.add(Vec<2>(4.0, k * dp), Vec<2>::Zero(), 1000.0, m, ParticleKind::wall);
  }
  InteractionParams<2> prm;
  prm.eos = eos;
  prm.h = std::sqrt(2.0) * dp;
  prm.viscosity.alpha = 0.02;
  prm.delta_sph.form = DeltaSph::Form::fourtakas;
  prm.gravity = Vec<2>(0.0, -g);
  CellList<2> cells(2.0 * prm.h, Vec<2>(-0.2, -0.2), Vec<2>(4.2, 3.2));
  Rates<2> r;
  const auto evaluate = [&] {
    cells.build(P.pos);
    update_pressure(P, eos);
    compute_rates(P, cells, prm, r);
  };
  for (int w = 0; w < 10; ++w) evaluate();
  std::vector<double> ms;
  for (int rep = 0; rep < reps; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 100; ++k) evaluate();
    ms.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * 10.0);
  }
  std::sort(ms.begin(), ms.end());
  std::printf("pair loop, %zu particles, %d thread(s): %.3f ms per evaluation (median of %d; "
              "min %.3f, max %.3f)\n", P.size(), threads, ms[ms.size() / 2], reps, ms.front(),
              ms.back());
  return 0;
}
