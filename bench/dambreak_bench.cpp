// 2-D dam break speed, the SPH side of bench/dambreak_vs_dualsphysics.sh: DualSPHysics'
// CaseDambreakVal2D (examples/main/01_DamBreak) particle for particle as its GenCase lays it out
// at dp = 0.01 m, with that case's physics, timed over the whole simulated window [0, t_end].
//
// Geometry: a water column 1 m wide and 2 m high at the left wall of a 4 m wide, 3 m high open
// tank; GenCase draws the fluid box first and the boundary faces over it, so the fluid sits at
// (i dp, k dp), i = 1..100, k = 1..200 (20,000 particles) with ONE layer of dynamic boundary
// particles on the wall lines: bottom (i dp, 0), i = 0..400, left and right (0 or 4 m, k dp),
// k = 1..300: 1,001 walls, 21,001 particles, as GenCase reports.
// Physics as the case: Verlet (VerletSteps 40), h = coefh sqrt(2) dp with coefh 1, alpha = 0.02,
// ViscoBoundFactor 1, Fourtakas delta-SPH 0.1 (DensityDT 2), c0 = 20 sqrt(g 2 m), CFL 0.2, no
// shifting, densities hydrostatic at the start.
//
// Usage: bench_dambreak [t_end=0.2] [threads=0]   (threads 0: the CPUs this process may use)
// Prints one line: "steps S wall W particles N", W the wall time of the steps [s] (the set-up
// before the first step not included, as DualSPHysics' "Simulation Runtime").

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "sph_client/sph/parallel.hpp"
#include "sph_client/sph/solver.hpp"
#include "sph_client/sph/tait_eos.hpp"

namespace {

using namespace wavebroker::sph;

constexpr double kDp = 0.01, kG = 9.81, kColumnW = 1.0, kColumnH = 2.0;
constexpr double kTankW = 4.0, kTankH = 3.0;

// DualSPHysics' lattice: fluid (i dp, k dp), walls on the lines x = 0, x = 4 m, z = 0.
Particles<2> gencase_dambreak(const TaitEos& eos) {
  Particles<2> P;
  const double m = eos.rho0 * kDp * kDp;
  const int nx = static_cast<int>(kColumnW / kDp + 0.5);
  const int nz = static_cast<int>(kColumnH / kDp + 0.5);
  for (int i = 1; i <= nx; ++i) {
    for (int k = 1; k <= nz; ++k) {
      const Vec<2> x(i * kDp, k * kDp);
      P.add(x, Vec<2>::Zero(), hydrostatic_density(eos, kG, kColumnH - x.y()), m,
            ParticleKind::fluid);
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

SolverConfig<2> case_config(const TaitEos& eos) {
  SolverConfig<2> cfg;
  cfg.interaction.eos = eos;
  cfg.interaction.h = std::sqrt(2.0) * kDp;  // coefh 1
  cfg.interaction.viscosity.alpha = 0.02;
  cfg.interaction.visco_bound_factor = 1.0;
  cfg.interaction.delta_sph.delta = 0.1;
  cfg.interaction.delta_sph.form = DeltaSph::Form::fourtakas;
  cfg.interaction.gravity = Vec<2>(0.0, -kG);
  cfg.scheme = SolverConfig<2>::Scheme::verlet;
  cfg.time_step.cfl = 0.2;
  const double margin = 0.2;
  cfg.domain_lower = Vec<2>(-margin, -margin);
  cfg.domain_upper = Vec<2>(kTankW + margin, kTankH + margin);
  return cfg;
}

}  // namespace

int main(int argc, char** argv) {
  const double t_end = argc > 1 ? std::atof(argv[1]) : 0.2;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 0;
  if (!(t_end > 0.0) || threads < 0) {
    std::fprintf(stderr, "usage: bench_dambreak [t_end > 0] [threads >= 0]\n");
    return 2;
  }
  set_thread_count(threads);
  TaitEos eos;
  eos.c0 = 20.0 * std::sqrt(kG * kColumnH);  // coefsound 20
  Solver<2> s(gencase_dambreak(eos), case_config(eos));
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t steps = 0;
  for (; s.time() < t_end; ++steps) s.step();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("steps %zu wall %.6f particles %zu\n", steps, wall, s.particles().size());
  return 0;
}
