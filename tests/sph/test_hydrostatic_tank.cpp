// Hydrostatic tank (STYLE.md tests, level 2 "analytic verification"): still water in a closed 2-D
// tank stays still and its pressure is hydrostatic, p = rho0 g (H - z), with the whole solver
// loop (sph_client/sph/solver.hpp) on particles from fill_tank (lattice_fill.hpp).
//
// Case: tank 0.4 m wide, still water H = 0.3 m, dp = 0.01 m, h = 2 dp (paper table 2),
// ceil(2h/dp) = 4 wall layers (full kernel support for a fluid particle next to the wall),
// rho0 = 1000 kg/m^3, gamma = 7, alpha = 0.01 and delta = 0.1 Fourtakas (paper section 2; the
// Fourtakas form removes the spurious hydrostatic diffusion flux, DualSPHysics DensityDT = 2),
// Symplectic, CFL = 0.2. c0 = 10 sqrt(g H) = 17.2 m/s: DualSPHysics' lower bound on c0
// (shared/notes/dualsphysics.md section 2); it keeps the density variation at the bottom at
// (1 + 7 gH/c0^2)^(1/7) - 1 = 1 %, the weakly-compressible target, and halves the steps of the
// default coefsound = 20. Wall density is floored at rho0 as DualSPHysics does.
// Run length 0.5 s (2147 steps, about 10 s on one core at -O2): 1 s took 23 s. The pressure at
// mid-depth carries the acoustic settling oscillation (+-1.5 % at 0.5 s, +-0.2 % at 3 s, measured
// with a longer run), so the gauge is averaged over the second half of the run; its mean settles
// at about +1.2 % above rho0 g (H - z) from 0.25 s to 3 s (measured).
// Tolerances marked "measured" are the values this test printed, with a margin stated next to it.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "sph_client/sph/lattice_fill.hpp"
#include "sph_client/sph/solver.hpp"
#include "sph_client/sph/tait_eos.hpp"

namespace wavebroker::sph {
namespace {

constexpr double kG = 9.81;      // [m/s^2]
constexpr double kWidth = 0.4;   // [m]
constexpr double kDepth = 0.3;   // still-water depth H [m]
constexpr double kTop = 0.35;    // top of the side walls [m]
constexpr double kDp = 0.01;     // [m]
constexpr double kRho0 = 1000.0; // [kg/m^3]

TEST(HydrostaticTank, FillPutsFluidAndWallsOnTheLattice) {
  TankSpec<2> spec;
  spec.dp = kDp;
  spec.lower = Vec<2>(0.0, 0.0);
  spec.upper = Vec<2>(kWidth, kTop);
  spec.water_level = kDepth;
  spec.layers = wall_layers_for(2.0 * kDp, kDp);
  spec.eos.c0 = 10.0 * std::sqrt(kG * kDepth);
  EXPECT_EQ(spec.layers, 4);
  const TankFill<2> fill = fill_tank(spec);
  EXPECT_EQ(fill.fluid_count, 40u * 30u);
  // bottom (40 + 2*4) x 4, sides 2 x 4 x 35
  EXPECT_EQ(fill.wall_count, 48u * 4u + 2u * 4u * 35u);
  const Particles<2>& P = fill.particles;
  ASSERT_EQ(P.size(), fill.fluid_count + fill.wall_count);
  for (std::size_t i = 0; i < P.size(); ++i) {
    EXPECT_DOUBLE_EQ(P.mass[i], kRho0 * kDp * kDp);
    const double depth = std::max(0.0, kDepth - P.pos[i].y());
    EXPECT_NEAR(spec.eos.pressure(P.rho[i]), kRho0 * kG * depth, 1e-6 * kRho0 * kG * kDepth);
    const bool inside = P.pos[i].x() > 0.0 && P.pos[i].x() < kWidth && P.pos[i].y() > 0.0;
    EXPECT_EQ(inside, P.kind[i] == ParticleKind::fluid) << i;
  }
  EXPECT_NEAR(P.pos[0].x(), 0.5 * kDp, 1e-12);
  EXPECT_NEAR(P.pos[0].y(), 0.5 * kDp, 1e-12);
  spec.dp = 0.03;  // 0.4 / 0.03 is not whole
  EXPECT_THROW(fill_tank(spec), InputError);
}

TEST(HydrostaticTank, StillWaterStaysHydrostatic) {
  const double h = 2.0 * kDp;
  TankSpec<2> spec;
  spec.dp = kDp;
  spec.lower = Vec<2>(0.0, 0.0);
  spec.upper = Vec<2>(kWidth, kTop);
  spec.water_level = kDepth;
  spec.layers = wall_layers_for(h, kDp);
  spec.g = kG;
  spec.eos.rho0 = kRho0;
  spec.eos.c0 = 10.0 * std::sqrt(kG * kDepth);
  TankFill<2> fill = fill_tank(spec);

  SolverConfig<2> cfg;
  cfg.interaction.eos = spec.eos;
  cfg.interaction.h = h;
  cfg.interaction.viscosity.alpha = 0.01;
  cfg.interaction.delta_sph.delta = 0.1;
  cfg.interaction.delta_sph.form = DeltaSph::Form::fourtakas;
  cfg.interaction.gravity = Vec<2>(0.0, -kG);
  cfg.time_step.cfl = 0.2;
  cfg.domain_lower = fill.wall_lower - Vec<2>::Constant(kDp);
  cfg.domain_upper = fill.wall_upper + Vec<2>(kDp, 0.05);

  const std::size_t n0 = fill.particles.size();
  double mass0 = 0.0;
  for (std::size_t i = 0; i < n0; ++i) {
    if (fill.particles.kind[i] == ParticleKind::fluid) mass0 += fill.particles.mass[i];
  }
  Solver<2> solver(std::move(fill.particles), cfg);

  const double t_end = 0.5;  // [s]
  double ke_max = 0.0, t_ke_max = 0.0, dt_min = 1e9, dt_max = 0.0;
  // Mid-depth gauge (x = 0.2, z = 0.15 m), sampled every 10th step over the second half of
  // the run (the acoustic settling oscillation, period about 4H/c0 = 0.07 s, is still visible:
  // the mean is the hydrostatic reading, the range is reported).
  const Vec<2> gauge(0.2, 0.15);
  const double t_avg = 0.5 * t_end;
  double p_sum = 0.0, p_lo = 1e300, p_hi = -1e300;
  std::size_t p_samples = 0;
  std::size_t crossed_max = 0;  // fluid particles outside the tank's inner faces, worst step
  const auto start = std::chrono::steady_clock::now();
  while (solver.time() < t_end) {
    const double dt = solver.step();
    dt_min = std::min(dt_min, dt);
    dt_max = std::max(dt_max, dt);
    if (solver.kinetic_energy() > ke_max) {
      ke_max = solver.kinetic_energy();
      t_ke_max = solver.time();
    }
    const Particles<2>& P = solver.particles();
    std::size_t crossed = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.kind[i] != ParticleKind::fluid) continue;
      if (!(P.pos[i].x() > 0.0 && P.pos[i].x() < kWidth && P.pos[i].y() > 0.0)) ++crossed;
    }
    crossed_max = std::max(crossed_max, crossed);
    if (solver.time() >= t_avg && solver.steps() % 10 == 0) {
      const double p = solver.pressure_at(gauge);
      p_sum += p;
      p_lo = std::min(p_lo, p);
      p_hi = std::max(p_hi, p);
      ++p_samples;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // (1) Pressure at mid-depth against rho0 g (H - z).
  const double z = gauge.y();
  const double p_exact = kRho0 * kG * (kDepth - z);
  const double p_end = solver.pressure_at(gauge);
  const double p_mean = p_sum / static_cast<double>(p_samples);
  const double p_err = (p_mean - p_exact) / p_exact;
  const double p_end_err = (p_end - p_exact) / p_exact;
  // Also at a quarter and three quarters of the depth, for the report.
  const double p_q1 = solver.pressure_at(Vec<2>(0.2, 0.075));
  const double p_q3 = solver.pressure_at(Vec<2>(0.2, 0.225));

  // (3) Energies: potential energy of the still water above the bottom, rho0 g H^2 W / 2.
  const double ke_end = solver.kinetic_energy();
  const double pe = 0.5 * kRho0 * kG * kDepth * kDepth * kWidth;

  // (4) Mass.
  const Particles<2>& P = solver.particles();
  double mass = 0.0;
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] == ParticleKind::fluid) {
      mass += P.mass[i];
      ++fluid;
    }
  }

  std::printf(
      "tank: t = %.4f s, %zu steps, %zu rate evaluations, dt in [%.3e, %.3e] s, loop %.2f s\n"
      "      p(0.2, 0.15) vs %.2f Pa: mean over t >= %.2f s %.2f Pa (error %+.3f %%, range %.2f .. "
      "%.2f Pa); at the end %.2f Pa (error %+.3f %%)\n"
      "      p(0.2, 0.075) = %.2f Pa vs %.2f; p(0.2, 0.225) = %.2f Pa vs %.2f\n"
      "      KE end %.4e J/m, KE max %.4e J/m at t = %.3f s, PE %.4e J/m, KE_end/PE %.3e, "
      "KE_max/PE %.3e\n"
      "      health: left %zu, bad rho %zu (worst %zu, %zu); crossed walls (worst) %zu\n",
      solver.time(), solver.steps(), solver.rate_evaluations(), dt_min, dt_max, seconds, p_exact,
      t_avg, p_mean, 100.0 * p_err, p_lo, p_hi, p_end, 100.0 * p_end_err, p_q1,
      kRho0 * kG * (kDepth - 0.075), p_q3,
      kRho0 * kG * (kDepth - 0.225), ke_end, ke_max, t_ke_max, pe, ke_end / pe, ke_max / pe,
      solver.health().left_domain, solver.health().bad_density,
      solver.worst_health().left_domain, solver.worst_health().bad_density, crossed_max);

  EXPECT_LT(std::abs(p_err), 0.02);  // the target; measured +1.17 %
  // Instantaneous readings over the averaging window: measured -0.41 % .. +2.68 %.
  EXPECT_GT(p_lo, 0.96 * p_exact);
  EXPECT_LT(p_hi, 1.04 * p_exact);
  EXPECT_EQ(solver.worst_health().left_domain, 0u);
  EXPECT_EQ(solver.worst_health().bad_density, 0u);
  EXPECT_EQ(crossed_max, 0u);
  EXPECT_LT(ke_end, ke_max);
  EXPECT_LT(ke_end / pe, 1e-5);  // measured 1.5e-7 (KE max / PE 1.4e-6, at t = 0.06 s)
  EXPECT_EQ(P.size(), n0);
  EXPECT_EQ(fluid, 1200u);
  EXPECT_EQ(mass, mass0);  // bit-exact: masses never change, same summation order per kind
}

// The same tank, shared by the short tests below.
SolverConfig<2> tank_config(const TankFill<2>& fill, const TaitEos& eos) {
  SolverConfig<2> cfg;
  cfg.interaction.eos = eos;
  cfg.interaction.h = 2.0 * kDp;
  cfg.interaction.delta_sph.delta = 0.1;
  cfg.interaction.delta_sph.form = DeltaSph::Form::fourtakas;
  cfg.interaction.gravity = Vec<2>(0.0, -kG);
  cfg.domain_lower = fill.wall_lower - Vec<2>::Constant(kDp);
  cfg.domain_upper = fill.wall_upper + Vec<2>(kDp, 0.05);
  return cfg;
}

TankFill<2> small_tank(TaitEos& eos) {
  TankSpec<2> spec;
  spec.dp = kDp;
  spec.lower = Vec<2>(0.0, 0.0);
  spec.upper = Vec<2>(0.1, 0.1);
  spec.water_level = 0.08;
  spec.layers = 4;
  spec.eos.c0 = 10.0 * std::sqrt(kG * 0.08);
  eos = spec.eos;
  return fill_tank(spec);
}

// Reordering into cell order every few steps permutes the particles but not the physics: the
// energy and a gauge agree with a run that never reorders to round-off (the sums run in another
// order), and Verlet (restarted after each reordering) runs the same case healthily.
TEST(HydrostaticTank, ReorderingAndVerletKeepTheSolution) {
  TaitEos eos;
  const TankFill<2> fill = small_tank(eos);
  SolverConfig<2> cfg = tank_config(fill, eos);
  cfg.reorder_every = 0;
  Solver<2> plain(fill.particles, cfg);
  cfg.reorder_every = 7;
  Solver<2> sorted(fill.particles, cfg);
  cfg.scheme = SolverConfig<2>::Scheme::verlet;
  Solver<2> verlet(fill.particles, cfg);
  for (int k = 0; k < 300; ++k) {
    plain.step();
    sorted.step();
    verlet.step();
  }
  EXPECT_DOUBLE_EQ(plain.time(), sorted.time());
  EXPECT_NEAR(sorted.kinetic_energy(), plain.kinetic_energy(), 1e-6 * plain.kinetic_energy());
  const Vec<2> x(0.05, 0.04);
  EXPECT_NEAR(sorted.pressure_at(x), plain.pressure_at(x), 1e-6 * plain.pressure_at(x));
  EXPECT_EQ(verlet.rate_evaluations(), 300u);
  EXPECT_EQ(plain.rate_evaluations(), 600u);
  EXPECT_TRUE(verlet.worst_health().ok());
  // Verlet against Symplectic: the same hydrostatic gauge within 3 % (measured: see printout).
  const double p_exact = kRho0 * kG * (0.08 - x.y());
  std::printf("small tank after 300 steps: p = %.2f (Symplectic), %.2f (Verlet) vs %.2f Pa\n",
              plain.pressure_at(x), verlet.pressure_at(x), p_exact);
  EXPECT_NEAR(verlet.pressure_at(x), p_exact, 0.03 * p_exact);
}

// Health counts, never removes: a fluid particle shot out of the domain and one with an
// out-of-range density are counted and kept.
TEST(HydrostaticTank, HealthCountsParticlesInTrouble) {
  // One fluid particle shot through the bottom wall, one with a bad density. By default the one
  // that leaves the domain is removed and counted (with its mass); with exclude_out_of_domain =
  // false it is kept and counted as out of the domain.
  for (bool exclude : {true, false}) {
    TaitEos eos;
    TankFill<2> fill = small_tank(eos);
    fill.particles.vel[0] = Vec<2>(0.0, -50.0);  // bottom-left fluid particle, into the wall
    fill.particles.rho[1] = 1.6 * kRho0;
    SolverConfig<2> cfg = tank_config(fill, eos);
    cfg.domain_lower = fill.wall_lower - Vec<2>::Constant(0.001);
    cfg.exclude_out_of_domain = exclude;
    const std::size_t n = fill.particles.size();
    const double m = fill.particles.mass[0];
    Solver<2> solver(std::move(fill.particles), cfg);
    EXPECT_EQ(solver.health().bad_density, 1u);
    EXPECT_EQ(solver.health().left_domain, 0u);
    const auto gone = [&] { return solver.health().left_domain + solver.health().excluded; };
    while (gone() == 0 && solver.steps() < 500) solver.step();
    EXPECT_GE(solver.worst_health().bad_density, 1u);
    EXPECT_FALSE(solver.worst_health().ok());
    if (exclude) {
      EXPECT_EQ(solver.health().excluded, 1u);
      EXPECT_EQ(solver.health().left_domain, 0u);
      EXPECT_EQ(solver.excluded_mass(), m);
      EXPECT_EQ(solver.particles().size(), n - 1);
    } else {
      EXPECT_GE(solver.worst_health().left_domain, 1u);
      EXPECT_EQ(solver.health().excluded, 0u);
      EXPECT_EQ(solver.particles().size(), n);
    }
  }
}

// Solver::step(dt_limit) takes exactly the limit when it is shorter than the CFL step (the coupling
// ends its sub-steps at the coupling time that way), and a run whose step stays far below h/c0
// is stopped with a clear error instead of crawling on; steps cut by the limit do not count.
TEST(HydrostaticTank, StepLimitAndTimeStepCollapse) {
  TaitEos eos;
  const TankFill<2> fill = small_tank(eos);
  SolverConfig<2> cfg = tank_config(fill, eos);
  {
    Solver<2> solver(fill.particles, cfg);
    const double natural = solver.step();
    EXPECT_GT(natural, 1e-5);
    EXPECT_EQ(solver.step(1e-5), 1e-5);
    EXPECT_EQ(solver.time(), natural + 1e-5);
    EXPECT_GT(solver.step(1.0), 1e-5);  // a limit above the CFL step changes nothing
  }
  // Every CFL step (0.2 h/c0 here) counts as short against 0.5 h/c0: the fifth one aborts.
  cfg.collapse_fraction = 0.5;
  cfg.collapse_steps = 5;
  {
    Solver<2> solver(fill.particles, cfg);
    for (int k = 0; k < 10; ++k) solver.step(1e-7);  // cut by the limit: not counted
    for (int k = 0; k < 4; ++k) solver.step();
    try {
      solver.step();
      ADD_FAILURE() << "no collapse reported";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("time step collapsed at t = "));
      EXPECT_THAT(e.what(), ::testing::HasSubstr("5 steps in a row"));
    }
  }
  cfg.collapse_fraction = -1.0;
  EXPECT_THROW(Solver<2>(fill.particles, cfg), InputError);
}

// 3-D fill: walls on the bottom and all four sides, counts and densities.
TEST(HydrostaticTank, Fill3dAndAFewSteps) {
  TankSpec<3> spec;
  spec.dp = kDp;
  spec.lower = Vec<3>(0.0, 0.0, 0.0);
  spec.upper = Vec<3>(0.06, 0.05, 0.06);
  spec.water_level = 0.04;
  spec.layers = 2;
  spec.eos.c0 = 10.0 * std::sqrt(kG * 0.04);
  const TankFill<3> fill = fill_tank(spec);
  EXPECT_EQ(fill.fluid_count, 6u * 5u * 4u);
  EXPECT_EQ(fill.wall_count, 10u * 9u * 8u - 6u * 5u * 6u);
  for (std::size_t i = 0; i < fill.particles.size(); ++i) {
    const double depth = std::max(0.0, 0.04 - fill.particles.pos[i].z());
    EXPECT_NEAR(spec.eos.pressure(fill.particles.rho[i]), kRho0 * kG * depth, 1e-6);
  }
  SolverConfig<3> cfg;
  cfg.interaction.eos = spec.eos;
  cfg.interaction.h = 1.5 * kDp;  // support 3 dp: 2 layers are not full support, fine for this
  cfg.interaction.gravity = Vec<3>(0.0, 0.0, -kG);
  cfg.domain_lower = fill.wall_lower - Vec<3>::Constant(kDp);
  cfg.domain_upper = fill.wall_upper + Vec<3>(kDp, kDp, 0.05);
  Solver<3> solver(fill.particles, cfg);
  for (int k = 0; k < 50; ++k) solver.step();
  EXPECT_TRUE(solver.worst_health().ok());
  EXPECT_GT(solver.time(), 0.0);
  EXPECT_TRUE(std::isfinite(solver.kinetic_energy()));
}

}  // namespace
}  // namespace wavebroker::sph

namespace wavebroker::sph {
namespace {

// Particle shifting in the solver (SolverConfig::shifting, particle_shifting.hpp): a block of
// water at rho0 translating at 0.3 m/s without gravity feels no force at all (p = 0 everywhere,
// no relative motion), so a close pair inside it stays as it is; with shifting the pair is
// pushed apart, the edges (free surface) are left alone and counted.
TEST(HydrostaticTank, ShiftingPushesAClosePairApart) {
  double separation[2] = {0.0, 0.0};
  std::size_t shifted[2] = {0, 0}, surface[2] = {0, 0};
  for (int on = 0; on < 2; ++on) {
    Particles<2> P;
    std::size_t a = 0, b = 0;
    for (int i = 0; i < 20; ++i) {
      for (int j = 0; j < 20; ++j) {
        if (i == 10 && j == 10) a = P.size();
        if (i == 11 && j == 10) b = P.size();
        P.add(Vec<2>((i + 0.5) * kDp, (j + 0.5) * kDp), Vec<2>(0.3, 0.0), kRho0,
              kRho0 * kDp * kDp, ParticleKind::fluid);
      }
    }
    P.pos[a] += Vec<2>(0.5 * kDp, 0.0);
    SolverConfig<2> cfg;
    cfg.interaction.eos.c0 = 10.0;
    cfg.interaction.h = 2.0 * kDp;
    cfg.domain_lower = Vec<2>(-0.1, -0.1);
    cfg.domain_upper = Vec<2>(0.4, 0.3);
    cfg.reorder_every = 0;  // a and b keep their indices
    cfg.shifting.coefficient = on ? 2.0 : 0.0;
    Solver<2> solver(std::move(P), cfg);
    for (int k = 0; k < 400; ++k) solver.step();
    const auto& Q = solver.particles();
    separation[on] = (Q.pos[a] - Q.pos[b]).norm();
    shifted[on] = solver.shifting_totals().shifted;
    surface[on] = solver.shifting_totals().free_surface;
    EXPECT_TRUE(solver.worst_health().ok());
  }
  EXPECT_NEAR(separation[0], 0.5 * kDp, 1e-9);
  EXPECT_EQ(shifted[0] + surface[0], 0u);
  EXPECT_GT(shifted[1], 0u);
  EXPECT_GT(surface[1], 0u);
  std::printf("close pair after 400 steps: %.3f dp without shifting, %.3f dp with\n",
              separation[0] / kDp, separation[1] / kDp);
  EXPECT_GT(separation[1], 0.8 * kDp);  // measured 0.838 dp (deterministic)
}

}  // namespace
}  // namespace wavebroker::sph
