// Ghost-node interpolation (sph_client/sph/ghost_interpolation.hpp, paper eqs. 10-14) and the
// wall pressure correction built on it (wall_correction.hpp, paper section 3.2, DualSPHysics'
// mDBC): exactness on linear fields where the kernel support is truncated, the fallbacks and
// their counts, the hydrostatic field continued into the wall, and the hydrostatic tank of
// test_hydrostatic_tank.cpp run with and without the correction.
// Tolerances marked "measured" are the values this test printed, with a margin stated next to it.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "sph_client/sph/cell_list.hpp"
#include "sph_client/sph/ghost_interpolation.hpp"
#include "sph_client/sph/lattice_fill.hpp"
#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/solver.hpp"
#include "sph_client/sph/tait_eos.hpp"
#include "sph_client/sph/wall_correction.hpp"
#include "sph_client/sph/wendland_kernel.hpp"

namespace wavebroker::sph {
namespace {

constexpr double kDp = 0.01;      // [m]
constexpr double kH = 2.0 * kDp;  // h/dp = 2 (paper table 2) [m]
constexpr double kRho0 = 1000.0;  // [kg/m^3]
constexpr double kG = 9.81;       // [m/s^2]

// A linear density field [kg/m^3] with gradients of 3 and 5 % of rho0 per h: large enough for
// the Shepard bias to show, small enough to stay a plausible density.
template <int D>
double linear_rho(const Vec<D>& x) {
  double f = kRho0 + 1500.0 * x[0] + 2500.0 * x[D - 1];
  if constexpr (D == 3) f += -1000.0 * x[1];
  return f;
}
template <int D>
Vec<D> linear_rho_grad() {
  Vec<D> g = Vec<D>::Zero();
  g[0] = 1500.0;
  g[D - 1] = 2500.0;
  if constexpr (D == 3) g[1] = -1000.0;
  return g;
}

// Lattice x = dp (i_0, .., i_{D-1}), |i_d| <= n sideways, -2n <= i_z <= 0: fluid filling the
// half-space z <= 0 around the origin, its free boundary (the top row) at z = 0. Mass rho0 dp^D,
// density linear_rho (so V = m / rho varies from particle to particle).
template <int D>
Particles<D> half_space_lattice(int n) {
  Particles<D> P;
  const double m = kRho0 * std::pow(kDp, D);
  std::array<int, D> i;
  i.fill(-n);
  i[D - 1] = -2 * n;
  for (;;) {
    Vec<D> x;
    for (int d = 0; d < D; ++d) x[d] = kDp * i[d];
    P.add(x, Vec<D>::Zero(), linear_rho<D>(x), m, ParticleKind::fluid);
    int d = D - 1;
    for (; d >= 0; --d) {
      if (++i[d] <= (d == D - 1 ? 0 : n)) break;
      i[d] = d == D - 1 ? -2 * n : -n;
    }
    if (d < 0) break;
  }
  return P;
}

template <int D>
CellList<D> cells_for(const Particles<D>& P, double margin = 0.1) {
  Vec<D> lo = P.pos[0], hi = P.pos[0];
  for (const Vec<D>& x : P.pos) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  CellList<D> cells(2.0 * kH, lo - Vec<D>::Constant(margin), hi + Vec<D>::Constant(margin));
  cells.build(P.pos);
  return cells;
}

// (a) The first-order interpolation reproduces a linear field to round-off next to the free
// boundary, where the Shepard mean is visibly biased; the Taylor shift (eq. 14) carries it on.
template <int D>
void linear_field_is_reproduced() {
  const Particles<D> P = half_space_lattice<D>(D == 2 ? 8 : 5);
  const CellList<D> cells = cells_for(P);
  const GhostInterpolator<D> gi(kH);
  GhostInterpolationParams shepard_only;
  shepard_only.det_min = 1e300;  // forces the fallback: the Shepard value at the same point
  const GhostInterpolator<D> gs(kH, shepard_only);
  // Three ghost nodes: interior (full support), 0.3 dp under the top row, 0.5 dp above it.
  for (const double z : {-5.0 * kDp, -0.3 * kDp, 0.5 * kDp}) {
    Vec<D> x_g = Vec<D>::Constant(0.37 * kDp);
    x_g[D - 1] = z;
    const GhostSample<D, 1> s = gi.density(P, cells, x_g);
    const GhostSample<D, 1> sh = gs.density(P, cells, x_g);
    const double exact = linear_rho<D>(x_g);
    const double err = std::abs(s.value() - exact) / exact;
    const double grad_err =
        (s.grad.col(0) - linear_rho_grad<D>()).norm() / linear_rho_grad<D>().norm();
    // Eq. (14) to a point 1.5 dp further down and 0.7 dp aside (where a wall particle would be).
    Vec<D> x_o = x_g;
    x_o[D - 1] -= 1.5 * kDp;
    x_o[0] += 0.7 * kDp;
    const double err_o = std::abs(s.extrapolate(x_o) - linear_rho<D>(x_o)) / exact;
    std::printf(
        "%dD ghost at z = %+.2f dp: %zu neighbours, sum VW %.4f, det %.4f, cond %.3f; "
        "first order %.10f (rel. error %.1e, gradient %.1e, at x_o %.1e), Shepard %.4f "
        "(error %+.3f kg/m^3), exact %.4f\n",
        D, z / kDp, s.neighbours, s.kernel_sum, s.det, s.cond, s.value(), err, grad_err, err_o,
        sh.value(), sh.value() - exact, exact);
    EXPECT_EQ(s.method, GhostMethod::first_order);
    EXPECT_EQ(sh.method, GhostMethod::shepard);
    EXPECT_LT(err, 1e-12);
    EXPECT_LT(grad_err, 1e-10);
    EXPECT_LT(err_o, 1e-12);
    if (z > -2.0 * kH) {
      EXPECT_GT(std::abs(sh.value() - exact), 1.0);  // truncated support: biased by > 1 kg/m^3
    }
  }
}

TEST(GhostInterpolation, LinearFieldExactAtATruncatedBoundary2d) {
  linear_field_is_reproduced<2>();
}
TEST(GhostInterpolation, LinearFieldExactAtATruncatedBoundary3d) {
  linear_field_is_reproduced<3>();
}

// Any per-particle quantity goes the same way: the velocity (K = D fields at once).
TEST(GhostInterpolation, VelocityComponentsTogether) {
  Particles<2> P = half_space_lattice<2>(8);
  const auto u = [](const Vec<2>& x) {
    return Vec<2>(0.1 + 2.0 * x.x() - 1.0 * x.y(), -3.0 * x.x());
  };
  for (std::size_t j = 0; j < P.size(); ++j) P.vel[j] = u(P.pos[j]);
  const CellList<2> cells = cells_for(P);
  const GhostInterpolator<2> gi(kH);
  const Vec<2> x_g(0.2 * kDp, -0.5 * kDp);
  const GhostSample<2, 2> s =
      gi.sample<2>(P, cells, x_g, [&P](std::size_t j) { return P.vel[j]; });
  ASSERT_EQ(s.method, GhostMethod::first_order);
  const Vec<2> x_o(0.2 * kDp, -3.0 * kDp);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(s.value(k), u(x_g)[k], 1e-12);
    EXPECT_NEAR(s.extrapolate(x_o, k), u(x_o)[k], 1e-12);
  }
  EXPECT_NEAR(s.grad(0, 0), 2.0, 1e-9);
  EXPECT_NEAR(s.grad(1, 0), -1.0, 1e-9);
  EXPECT_NEAR(s.grad(0, 1), -3.0, 1e-9);
  EXPECT_NEAR(s.grad(1, 1), 0.0, 1e-9);
}

// The point search of the cell list against brute force, including points outside the box.
TEST(GhostInterpolation, CellListPointSearchMatchesBruteForce) {
  const Particles<2> P = half_space_lattice<2>(8);
  const CellList<2> cells = cells_for(P, 0.0);  // box = the lattice's bounding box
  for (const Vec<2>& x : {Vec<2>(0.0013, -0.02), Vec<2>(0.09, 0.03), Vec<2>(-0.11, -0.09)}) {
    std::vector<std::size_t> found;
    cells.for_each_near(x, 2.0 * kH, [&](std::size_t j, const Vec<2>& r, double d) {
      EXPECT_NEAR((r - (x - P.pos[j])).norm(), 0.0, 1e-15);
      EXPECT_NEAR(d, r.norm(), 1e-15);
      found.push_back(j);
    });
    std::vector<std::size_t> brute;
    for (std::size_t j = 0; j < P.size(); ++j) {
      if ((x - P.pos[j]).squaredNorm() < 4.0 * kH * kH) brute.push_back(j);
    }
    std::sort(found.begin(), found.end());
    EXPECT_EQ(found, brute);
    EXPECT_FALSE(brute.empty());
  }
}

// (b) Fallbacks. No neighbour: none. One line of neighbours: the gradient across the line is
// undefined (det A = 0): Shepard. Few neighbours at the edge of the support: Shepard.
TEST(GhostInterpolation, FallbacksWhenIllConditionedOrEmpty) {
  Particles<2> P;
  const double m = kRho0 * kDp * kDp;
  for (int i = -10; i <= 10; ++i) {
    const Vec<2> x(kDp * i, 0.0);
    P.add(x, Vec<2>::Zero(), linear_rho<2>(x), m, ParticleKind::fluid);
  }
  const CellList<2> cells = cells_for(P, 0.3);
  const GhostInterpolator<2> gi(kH);
  const Vec<2> on_line(0.3 * kDp, 0.0), beside(0.3 * kDp, 0.5 * kDp), far(0.0, 0.2),
      edge(0.0, 1.9 * kH);
  const GhostSample<2, 1> a = gi.density(P, cells, on_line);
  const GhostSample<2, 1> b = gi.density(P, cells, beside);
  const GhostSample<2, 1> c = gi.density(P, cells, far);
  const GhostSample<2, 1> e = gi.density(P, cells, edge);
  std::printf("line: det %.2e (on it), %.2e (beside); edge: sum VW %.2e; far: %zu neighbours\n",
              a.det, b.det, e.kernel_sum, c.neighbours);
  EXPECT_EQ(a.method, GhostMethod::shepard);
  EXPECT_EQ(b.method, GhostMethod::shepard);
  EXPECT_EQ(e.method, GhostMethod::shepard);
  EXPECT_LT(e.kernel_sum, 0.1);
  EXPECT_EQ(c.method, GhostMethod::none);
  EXPECT_EQ(c.neighbours, 0u);
  EXPECT_EQ(b.grad.col(0), Vec<2>::Zero());
  // The Shepard value itself, against a brute-force sum.
  const WendlandKernel<2> W{kH};
  double num = 0.0, den = 0.0;
  for (std::size_t j = 0; j < P.size(); ++j) {
    const double r = (beside - P.pos[j]).norm();
    num += m * W.W(r);  // V rho = m
    den += m / P.rho[j] * W.W(r);
  }
  EXPECT_NEAR(b.value(), num / den, 1e-9);
  // A non-fluid neighbour is never used.
  Particles<2> walls = P;
  for (auto& k : walls.kind) k = ParticleKind::wall;
  const CellList<2> wcells = cells_for(walls, 0.3);
  EXPECT_EQ(gi.density(walls, wcells, beside).method, GhostMethod::none);
}

// (b) The wall correction takes each path when expected and counts it; fluid particles and
// boundary particles without a ghost offset are left alone.
TEST(WallCorrection, CountsEachPath) {
  Particles<2> P;
  const double m = kRho0 * kDp * kDp;
  for (int i = 0; i <= 20; ++i) {  // a block 0 <= x <= 0.2, 0 <= z <= 0.1
    for (int k = 0; k <= 10; ++k) {
      const Vec<2> x(kDp * i, kDp * k);
      P.add(x, Vec<2>::Zero(), linear_rho<2>(x), m, ParticleKind::fluid);
    }
  }
  for (int i = 50; i <= 70; ++i) {  // a single line at z = 0.05
    const Vec<2> x(kDp * i, 0.05);
    P.add(x, Vec<2>::Zero(), linear_rho<2>(x), m, ParticleKind::fluid);
  }
  const std::size_t nf = P.size();
  const Vec<2> up(0.0, kDp);
  P.add(Vec<2>(0.1, -0.5 * kDp), Vec<2>::Zero(), kRho0, m, ParticleKind::wall, up);  // first order
  P.add(Vec<2>(0.6, 0.04), Vec<2>::Zero(), kRho0, m, ParticleKind::wall, up);        // Shepard
  P.add(Vec<2>(0.4, 0.3), Vec<2>::Zero(), 1234.0, m, ParticleKind::wall, -up);       // none
  P.add(Vec<2>(0.3, 0.3), Vec<2>::Zero(), 1111.0, m, ParticleKind::wall);            // no ghost
  const Particles<2> before = P;
  const CellList<2> cells = cells_for(P, 0.1);

  InteractionParams<2> prm;
  prm.eos.rho0 = kRho0;
  prm.eos.c0 = 20.0;
  prm.h = kH;
  prm.gravity = Vec<2>(0.0, -kG);
  WallCorrectionParams wc;
  wc.enabled = true;
  const WallCorrectionStats st = correct_wall_densities(P, cells, prm, wc);
  EXPECT_EQ(st.first_order, 1u);
  EXPECT_EQ(st.shepard, 1u);
  EXPECT_EQ(st.none, 1u);
  EXPECT_EQ(st.clamped, 0u);
  EXPECT_EQ(st.corrected(), 3u);
  for (std::size_t j = 0; j < nf; ++j) EXPECT_EQ(P.rho[j], before.rho[j]);
  EXPECT_NEAR(P.rho[nf], linear_rho<2>(P.pos[nf]), 1e-9);  // eq. (14) of the linear field
  // Shepard on the line (the ghost node lies on it), plus the hydrostatic shift of dp.
  const GhostSample<2, 1> s = GhostInterpolator<2>(kH).density(before, cells, Vec<2>(0.6, 0.05));
  EXPECT_NEAR(P.rho[nf + 1], s.value() + kRho0 * kG * kDp / (20.0 * 20.0), 1e-9);
  EXPECT_EQ(P.rho[nf + 2], kRho0);
  EXPECT_EQ(P.rho[nf + 3], 1111.0);

  // A light wall is raised to rho0 and counted: a light line makes the Shepard value, shift
  // included, fall below rho0.
  P = before;
  for (std::size_t j = nf - 21; j < nf; ++j) P.rho[j] = 900.0;
  const WallCorrectionStats st2 = correct_wall_densities(P, cells, prm, wc);
  EXPECT_EQ(st2.shepard, 1u);
  EXPECT_EQ(st2.clamped, 1u);
  EXPECT_EQ(P.rho[nf + 1], kRho0);

  // The rates of corrected walls are dropped, the others kept.
  std::vector<double> drho(P.size(), 1.0);
  zero_corrected_density_rates(P, drho);
  for (std::size_t j = 0; j < nf; ++j) EXPECT_EQ(drho[j], 1.0);
  EXPECT_EQ(drho[nf], 0.0);
  EXPECT_EQ(drho[nf + 2], 0.0);
  EXPECT_EQ(drho[nf + 3], 1.0);
}

// ---- The hydrostatic tank --------------------------------------------------------------------

constexpr double kWidth = 0.4;  // [m], as test_hydrostatic_tank.cpp
constexpr double kDepth = 0.3;  // still-water depth H [m]
constexpr double kTop = 0.36;   // top of the side walls [m] (0.35 there: not a whole 0.02 m)

TankSpec<2> tank_spec(double dp, double h) {
  TankSpec<2> spec;
  spec.dp = dp;
  spec.lower = Vec<2>(0.0, 0.0);
  spec.upper = Vec<2>(kWidth, kTop);
  spec.water_level = kDepth;
  spec.layers = wall_layers_for(h, dp);
  spec.g = kG;
  spec.eos.rho0 = kRho0;
  spec.eos.c0 = 10.0 * std::sqrt(kG * kDepth);
  return spec;
}

SolverConfig<2> tank_config(const TankFill<2>& fill, const TaitEos& eos, double dp, double h) {
  SolverConfig<2> cfg;
  cfg.interaction.eos = eos;
  cfg.interaction.h = h;
  cfg.interaction.viscosity.alpha = 0.01;
  cfg.interaction.delta_sph.delta = 0.1;
  cfg.interaction.delta_sph.form = DeltaSph::Form::fourtakas;
  cfg.interaction.gravity = Vec<2>(0.0, -kG);
  cfg.time_step.cfl = 0.2;
  cfg.domain_lower = fill.wall_lower - Vec<2>::Constant(dp);
  cfg.domain_upper = fill.wall_upper + Vec<2>(dp, 0.05);
  return cfg;
}

// The hydrostatic field continues linearly into the wall: on the tank's initial (hydrostatic)
// state, every wall particle below the still water gets the hydrostatic density of its own
// depth, which fill_tank gave it.
TEST(WallCorrection, HydrostaticFieldContinuesIntoTheWall) {
  const TankSpec<2> spec = tank_spec(kDp, kH);
  TankFill<2> fill = fill_tank(spec);
  const Particles<2> before = fill.particles;
  SolverConfig<2> cfg = tank_config(fill, spec.eos, kDp, kH);
  CellList<2> cells(2.0 * kH, cfg.domain_lower, cfg.domain_upper);
  cells.build(fill.particles.pos);
  WallCorrectionParams wc;
  const WallCorrectionStats st = correct_wall_densities(fill.particles, cells, cfg.interaction, wc);
  double worst = 0.0;
  std::size_t checked = 0;
  for (std::size_t b = fill.fluid_count; b < fill.particles.size(); ++b) {
    // Below the water by more than 2h: the ghost node's support is all fluid or wall.
    if (fill.particles.pos[b].y() > kDepth - 2.0 * kH) continue;
    worst = std::max(worst, std::abs(fill.particles.rho[b] - before.rho[b]));
    ++checked;
  }
  // The Tait density is not linear in depth (eq. 8): rho(d) = rho0 (1 + k d)^(1/gamma),
  // k = rho0 g / B, has |rho''| <= rho0 (1/gamma)(1 - 1/gamma) k^2, so a linear continuation over
  // the ghost-wall distance L = 2 (layers - 1/2) dp misses it by about |rho''| L^2 / 2 (the stiff
  // c0 = 10 sqrt(g H) makes this 0.016 kg/m^3, 4 Pa, 0.14 % of rho0 g H).
  const double k = kRho0 * kG / spec.eos.B(), gm = spec.eos.gamma;
  const double L = 2.0 * (spec.layers - 0.5) * kDp;
  const double curvature_miss = 0.5 * kRho0 * (1.0 / gm) * (1.0 - 1.0 / gm) * k * k * L * L;
  std::printf("tank walls: %zu first order, %zu Shepard, %zu none; below the water: %zu walls, "
              "worst |rho_b - rho_hydrostatic| = %.2e kg/m^3 (Tait curvature estimate %.2e)\n",
              st.first_order, st.shepard, st.none, checked, worst, curvature_miss);
  EXPECT_EQ(st.corrected(), fill.wall_count);
  EXPECT_GT(checked, fill.wall_count / 2);
  EXPECT_LT(worst, 2.0 * curvature_miss);  // measured 1.42e-2 against the estimate 1.63e-2
}

struct TankRun {
  double p_mean_err = 0.0;   // mid-depth gauge, mean over the second half, relative
  double gap = 0.0;          // mean over the second half: lowest fluid row - first wall layer [m]
  double noise = 0.0;        // mean over samples of std(p - p_hyd), first two rows [Pa]
  double offset = 0.0;       // mean over samples of mean(p - p_hyd), first two rows [Pa]
  std::size_t fluid = 0, fluid0 = 0, walls = 0, crossed = 0;
  Health worst;
  WallCorrectionStats stats;
  std::size_t steps = 0;
  double seconds = 0.0;
};

// Gap and near-bottom pressure of one particle state: the lowest fluid row in the middle half of
// the tank (away from the side walls) against the first wall layer at z = -dp/2, and the pressure
// of the fluid in the first two rows (all of the width) against rho0 g (H - z).
void measure_bottom(const Particles<2>& P, const TaitEos& eos, double dp, double& gap,
                    double& noise, double& offset) {
  double z_min = 1e300;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] == ParticleKind::fluid) z_min = std::min(z_min, P.pos[i].y());
  }
  double gsum = 0.0;
  std::size_t gn = 0;
  double s1 = 0.0, s2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != ParticleKind::fluid) continue;
    const Vec<2>& x = P.pos[i];
    if (x.y() < z_min + 0.5 * dp && x.x() > 0.25 * kWidth && x.x() < 0.75 * kWidth) {
      gsum += x.y() - (-0.5 * dp);
      ++gn;
    }
    if (x.y() < z_min + 1.5 * dp) {
      const double d = eos.pressure(P.rho[i]) - kRho0 * kG * (kDepth - x.y());
      s1 += d;
      s2 += d * d;
      ++n;
    }
  }
  gap = gsum / static_cast<double>(gn);
  offset = s1 / static_cast<double>(n);
  noise = std::sqrt(std::max(0.0, s2 / static_cast<double>(n) - offset * offset));
}

// How the walls start: with the hydrostatic density of their depth (fill_tank), or at rho0.
enum class WallStart { hydrostatic, rho0 };

TankRun run_tank(bool correction, WallStart walls, double dp, double t_end) {
  const double h = 2.0 * dp;
  const TankSpec<2> spec = tank_spec(dp, h);
  TankFill<2> fill = fill_tank(spec);
  if (walls == WallStart::rho0) {
    for (std::size_t b = fill.fluid_count; b < fill.particles.size(); ++b) {
      fill.particles.rho[b] = kRho0;
    }
  }
  SolverConfig<2> cfg = tank_config(fill, spec.eos, dp, h);
  cfg.wall_correction.enabled = correction;
  TankRun out;
  out.fluid0 = fill.fluid_count;
  out.walls = fill.wall_count;
  Solver<2> solver(std::move(fill.particles), cfg);
  const Vec<2> gauge(0.2, 0.15);
  const double p_exact = kRho0 * kG * (kDepth - gauge.y());
  double p_sum = 0.0, gap_sum = 0.0, noise_sum = 0.0, off_sum = 0.0;
  std::size_t samples = 0;
  const auto start = std::chrono::steady_clock::now();
  while (solver.time() < t_end) {
    solver.step();
    const Particles<2>& P = solver.particles();
    std::size_t crossed = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.kind[i] != ParticleKind::fluid) continue;
      if (!(P.pos[i].x() > 0.0 && P.pos[i].x() < kWidth && P.pos[i].y() > 0.0)) ++crossed;
    }
    out.crossed = std::max(out.crossed, crossed);
    if (solver.time() >= 0.5 * t_end && solver.steps() % 5 == 0) {
      double gap, noise, offset;
      measure_bottom(P, spec.eos, dp, gap, noise, offset);
      p_sum += solver.pressure_at(gauge);
      gap_sum += gap;
      noise_sum += noise;
      off_sum += offset;
      ++samples;
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double k = 1.0 / static_cast<double>(samples);
  out.p_mean_err = (p_sum * k - p_exact) / p_exact;
  out.gap = gap_sum * k;
  out.noise = noise_sum * k;
  out.offset = off_sum * k;
  for (std::size_t i = 0; i < solver.particles().size(); ++i) {
    out.fluid += solver.particles().kind[i] == ParticleKind::fluid ? 1 : 0;
  }
  out.worst = solver.worst_health();
  out.stats = solver.wall_correction_stats();
  out.steps = solver.steps();
  return out;
}

void print_run(const char* name, const TankRun& r, double dp) {
  const double rgH = kRho0 * kG * kDepth;
  std::printf(
      "%s: %zu steps, %.2f s; gap %.4f dp; bottom rows p - p_hyd: mean %+.1f Pa (%+.2f %% of "
      "rho0 g H), std %.1f Pa (%.2f %%); mid-depth p error %+.3f %%; fluid %zu/%zu, crossed %zu, "
      "health %zu/%zu; walls %zu first order, %zu Shepard, %zu none\n",
      name, r.steps, r.seconds, r.gap / dp, r.offset, 100.0 * r.offset / rgH, r.noise,
      100.0 * r.noise / rgH, 100.0 * r.p_mean_err, r.fluid, r.fluid0, r.crossed,
      r.worst.left_domain, r.worst.bad_density, r.stats.first_order, r.stats.shepard,
      r.stats.none);
}

// (c) The hydrostatic tank of test_hydrostatic_tank.cpp (0.4 m wide, H = 0.3 m, h = 2 dp,
// 4 wall layers, c0 = 10 sqrt(g H), alpha 0.01, delta 0.1 Fourtakas, Symplectic, CFL 0.2) at the
// coarser dp = 0.02 m (15 rows of fluid, 300 particles) for 0.5 s (about 1080 steps), with and
// without the correction, and with the walls starting hydrostatic (fill_tank) or at rho0.
// "Gap": mean height of the lowest fluid row in the middle half of the tank above the first
// wall layer (z = -dp/2); dp at the start, the lattice spacing. Noise: std of p - rho0 g (H - z)
// over the fluid in the first two rows, averaged over samples in the second half of the run.
//
// Measured (dp = 0.02 m, 0.5 s, one thread; the same run at dp = 0.01 m in brackets):
//   walls start  correction  gap [dp]        bottom-row noise [Pa]   mid-depth p error
//   hydrostatic  off         0.999 (0.999)   13.6 (5.1)              +1.25 % (+1.17 %)
//   hydrostatic  on          1.000 (1.000)    8.0 (2.2)              +1.76 % (+1.32 %)
//   rho0         off         0.867 (0.826)   625  (454)              +1.12 % (+2.20 %)
//   rho0         on          identical to "hydrostatic, on": the first evaluation replaces
//                            the walls' densities, so how they start does not matter.
// So in this still tank plain DBC does not hold the fluid off the wall (the paper's gap): with
// hydrostatic walls it already sits at dp, and with walls at rho0 it sinks into them (0.87 dp)
// until their continuity equation has compressed them enough, with 600 Pa (20 % of rho0 g H)
// of pressure noise next to the bottom. The correction keeps the fluid at dp in both cases and
// lowers the noise 1.7x (hydrostatic start) and 80x (rho0 start). The assertions are therefore
// on the distance from dp, |gap - dp|, not on the gap alone.
TEST(WallCorrection, HydrostaticTankKeepsTheFluidAtDpFromTheWall) {
  const double dp = 0.02, t_end = 0.5;
  const TankRun dbc = run_tank(false, WallStart::hydrostatic, dp, t_end);
  const TankRun mdbc = run_tank(true, WallStart::hydrostatic, dp, t_end);
  const TankRun dbc0 = run_tank(false, WallStart::rho0, dp, t_end);
  const TankRun mdbc0 = run_tank(true, WallStart::rho0, dp, t_end);
  print_run("DBC,  hydrostatic walls", dbc, dp);
  print_run("mDBC, hydrostatic walls", mdbc, dp);
  print_run("DBC,  walls at rho0    ", dbc0, dp);
  print_run("mDBC, walls at rho0    ", mdbc0, dp);

  const auto miss = [dp](const TankRun& r) { return std::abs(r.gap - dp) / dp; };
  EXPECT_LT(miss(mdbc), 0.01);   // measured 3e-4 (DBC 1e-3)
  EXPECT_LT(miss(mdbc0), 0.01);
  EXPECT_LT(miss(mdbc0), miss(dbc0));  // measured 3e-4 against 0.133
  EXPECT_GT(miss(dbc0), 0.05);         // DBC from rho0 does sink into the wall
  // The initial wall density is overwritten at the first evaluation: the same run bit for bit.
  EXPECT_EQ(mdbc0.gap, mdbc.gap);
  EXPECT_EQ(mdbc0.noise, mdbc.noise);
  // Bottom-row pressure noise: lower with the correction (measured 8.0 against 13.6 and 625 Pa).
  EXPECT_LT(mdbc.noise, dbc.noise);
  EXPECT_LT(mdbc0.noise, 0.1 * dbc0.noise);
  EXPECT_LT(mdbc.noise, 0.01 * kRho0 * kG * kDepth);
  // Every wall went through the correction (the ones above the water by Shepard or none).
  EXPECT_EQ(mdbc.stats.corrected(), mdbc.walls);
  EXPECT_GT(mdbc.stats.first_order, 0u);
  EXPECT_EQ(dbc.stats.corrected(), 0u);
  for (const TankRun* r : {&dbc, &mdbc, &dbc0, &mdbc0}) {
    EXPECT_LT(std::abs(r->p_mean_err), 0.02);  // the target; measured up to +1.76 %
    EXPECT_EQ(r->fluid, r->fluid0);
    EXPECT_EQ(r->crossed, 0u);
    EXPECT_TRUE(r->worst.ok());
  }
}

}  // namespace
}  // namespace wavebroker::sph
