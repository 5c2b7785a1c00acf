// Open boundaries (sph_client/sph/open_boundary.hpp, buffer_zone.hpp, boundary_values.hpp; paper
// section 3.1, table 1): the time interpolation of the coupling levels, the conversion rules on a
// hand-made particle set, the outlet extrapolation of a hydrostatic field through ghost nodes,
// and two solver runs in a flat channel with an inlet and an outlet: still water stays still,
// and a uniform current flows through with balanced inflow and outflow and closed bookkeeping.
// Channel: dp = 0.025 m, h = 2 dp, H = 0.2 m (8 rows), fluid 0.5 m long (160 particles), 8-layer
// zones (64 particles each), 4 bed layers with the wall correction, c0 = 10 sqrt(g H),
// Symplectic, CFL 0.2, alpha 0.01, Fourtakas delta 0.1, visco_bound_factor 0.
// Tolerances marked "measured" are the values this test printed, with a margin stated next to it.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "sph_client/sph/boundary_values.hpp"
#include "sph_client/sph/buffer_zone.hpp"
#include "sph_client/sph/cell_list.hpp"
#include "sph_client/sph/open_boundary.hpp"
#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/solver.hpp"
#include "sph_client/sph/tait_eos.hpp"

namespace wavebroker::sph {
namespace {

constexpr double kG = 9.81;       // [m/s^2]
constexpr double kRho0 = 1000.0;  // [kg/m^3]

// ---- (3) time interpolation ----------------------------------------------------------------

TEST(OpenBoundaryValues, ProfileIsLinearInZAndClamped) {
  const VelocityProfile u{{0.0, 0.1, 0.3}, {1.0, 2.0, 0.0}};
  EXPECT_EQ(u.at(-1.0), 1.0);
  EXPECT_EQ(u.at(0.0), 1.0);
  EXPECT_DOUBLE_EQ(u.at(0.05), 1.5);
  EXPECT_EQ(u.at(0.1), 2.0);
  EXPECT_DOUBLE_EQ(u.at(0.2), 1.0);
  EXPECT_EQ(u.at(0.3), 0.0);
  EXPECT_EQ(u.at(5.0), 0.0);
  EXPECT_EQ(VelocityProfile::uniform(0.3).at(-7.0), 0.3);
  EXPECT_THROW((VelocityProfile{{0.0, 0.0}, {1.0, 1.0}}.validate("x")), InputError);
  EXPECT_THROW((VelocityProfile{{0.0}, {1.0, 1.0}}.validate("x")), InputError);
  EXPECT_THROW((VelocityProfile{{}, {}}.validate("x")), InputError);
}

TEST(OpenBoundaryValues, TwoLevelsAreInterpolatedLinearlyAndExactAtBothEnds) {
  const ZoneValues v0{{{0.0, 0.2}, {0.1, -0.3}}, 0.01};
  const ZoneValues v1{{{0.0, 0.2}, {0.7, 0.2}}, -0.02};
  ZoneValuesSource src(ZoneValues{VelocityProfile::uniform(0.0), 0.0});
  const double t0 = 1.3, t1 = 1.3 + 0.05;  // one coupling step [s]
  src.set_levels(t0, v0, t1, v1);
  const ZoneValues a = src.at(t0), b = src.at(t1);
  EXPECT_EQ(a.u.u, v0.u.u);  // bit for bit
  EXPECT_EQ(a.eta, v0.eta);
  EXPECT_EQ(b.u.u, v1.u.u);
  EXPECT_EQ(b.eta, v1.eta);
  // Held outside [t0, t1].
  EXPECT_EQ(src.at(t0 - 1.0).eta, v0.eta);
  EXPECT_EQ(src.at(t1 + 1.0).eta, v1.eta);
  // Linear in between: at the SPH sub-steps of the coupling step, and the second difference of
  // three equally spaced samples vanishes.
  double worst = 0.0;
  for (int k = 1; k < 10; ++k) {
    const double t = t0 + (t1 - t0) * k / 10.0;
    const double s = (t - t0) / (t1 - t0);
    const ZoneValues v = src.at(t);
    worst = std::max(worst, std::abs(v.eta - ((1 - s) * v0.eta + s * v1.eta)));
    for (std::size_t i = 0; i < 2; ++i) {
      worst = std::max(worst, std::abs(v.u.u[i] - ((1 - s) * v0.u.u[i] + s * v1.u.u[i])));
    }
    EXPECT_NEAR(src.weight(t), k / 10.0, 1e-12);
  }
  EXPECT_LT(worst, 1e-15);  // measured 0 or 1 ulp
  const double tm = 0.5 * (t0 + t1), dt = 0.01;
  const double second = src.at(tm - dt).u.at(0.1) - 2.0 * src.at(tm).u.at(0.1) +
                        src.at(tm + dt).u.at(0.1);
  EXPECT_NEAR(second, 0.0, 1e-15);
  EXPECT_NEAR(src.at(tm).u.at(0.1), 0.5 * (-0.1 + 0.45), 1e-14);  // z and t at once
  // Bad levels.
  EXPECT_THROW(src.set_levels(t1, v0, t0, v1), InputError);
  ZoneValues other = v1;
  other.u.z = {0.0, 0.25};
  EXPECT_THROW(src.set_levels(t0, v0, t1, other), InputError);
  // A function source.
  ZoneValuesSource f([](double t) { return ZoneValues{VelocityProfile::uniform(2.0 * t), t}; });
  EXPECT_EQ(f.at(0.25).u.at(0.0), 0.5);
  EXPECT_EQ(f.at(0.25).eta, 0.25);
}

// ---- the channel -----------------------------------------------------------------------------

// A flat channel: bed at z = 0, still water H, fluid between the inlet threshold x = 0 and the
// outlet threshold x = L, 8-layer buffer zones beyond both, a bed of DBC walls under all of it.
struct Channel {
  double dp = 0.025, H = 0.2, L = 0.5, z_top = 0.4;
  int wall_layers = 4, layers = 8;
  double h() const { return 2.0 * dp; }
  TaitEos eos() const {
    TaitEos e;
    e.rho0 = kRho0;
    e.c0 = 10.0 * std::sqrt(kG * H);
    return e;
  }
  double W() const { return layers * dp; }
  Vec<2> lower() const { return Vec<2>(-W() - 3.0 * h(), -(wall_layers + 2) * dp); }
  Vec<2> upper() const { return Vec<2>(L + W() + 3.0 * h(), z_top + 2.0 * dp); }

  // Fluid on the lattice x = (i + 1/2) dp in (0, L), hydrostatic, velocity u0; bed walls from
  // 2h beyond the outer ends of the zones.
  Particles<2> fill(double u0) const {
    Particles<2> P;
    const TaitEos e = eos();
    const double m = kRho0 * dp * dp;
    const int nx = static_cast<int>(std::lround(L / dp));
    const int nz = static_cast<int>(std::lround(H / dp));
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < nz; ++j) {
        const double z = (j + 0.5) * dp;
        P.add(Vec<2>((i + 0.5) * dp, z), Vec<2>(u0, 0.0), hydrostatic_density(e, kG, H - z), m,
              ParticleKind::fluid);
      }
    }
    const int extra = static_cast<int>(std::lround((W() + 2.0 * h()) / dp));
    for (int i = -extra; i < nx + extra; ++i) {
      for (int k = 0; k < wall_layers; ++k) {
        const double z = -(k + 0.5) * dp;
        P.add(Vec<2>((i + 0.5) * dp, z), Vec<2>::Zero(), hydrostatic_density(e, kG, H - z), m,
              ParticleKind::wall, Vec<2>(0.0, -2.0 * z));
      }
    }
    return P;
  }

  OpenBoundaryParams<2> ob_params() const {
    OpenBoundaryParams<2> p;
    p.eos = eos();
    p.g = kG;
    p.h = h();
    p.dp = dp;
    p.swl = H;
    p.domain_lower = lower();
    p.domain_upper = upper();
    return p;
  }
  BufferZoneSpec zone(ParticleKind kind) const {
    BufferZoneSpec s;
    s.kind = kind;
    s.side = kind == ParticleKind::inlet ? BufferZoneSpec::Side::left
                                         : BufferZoneSpec::Side::right;
    s.x_threshold = kind == ParticleKind::inlet ? 0.0 : L;
    s.layers = layers;
    s.dp = dp;
    s.z_bed = 0.0;
    s.z_top = z_top;
    return s;
  }
  SolverConfig<2> solver_config() const {
    SolverConfig<2> cfg;
    cfg.interaction.eos = eos();
    cfg.interaction.h = h();
    cfg.interaction.viscosity.alpha = 0.01;
    cfg.interaction.delta_sph.delta = 0.1;
    cfg.interaction.delta_sph.form = DeltaSph::Form::fourtakas;
    cfg.interaction.gravity = Vec<2>(0.0, -kG);
    // No viscous drag from the bed (DualSPHysics' wave examples: ViscoBoundFactor = 0), so that a
    // uniform current over the flat bed is an exact solution.
    cfg.interaction.visco_bound_factor = 0.0;
    // The bed with the wall pressure correction (paper section 3.2). With plain DBC the bed
    // drags the current (measured at 3 s: mean u 0.0905 m/s, fluid 160 -> 167, outflow 92 for
    // inflow 99, level up 5 mm); with the correction: 0.0996 m/s, 160 -> 161, 95 for 96.
    cfg.wall_correction.enabled = true;
    cfg.time_step.cfl = 0.2;
    cfg.domain_lower = lower();
    cfg.domain_upper = upper();
    return cfg;
  }
};

std::size_t count_kind(const Particles<2>& P, ParticleKind k) {
  return static_cast<std::size_t>(std::count(P.kind.begin(), P.kind.end(), k));
}

// ---- (4) conversion rules ----------------------------------------------------------------------

TEST(OpenBoundaryConversion, HandMadeParticlesFollowTheRules) {
  Channel ch;
  ch.dp = 0.1;  // a coarse lattice: L = 0.5 is 5 dp, W = 0.8 m
  OpenBoundaryParams<2> prm = ch.ob_params();
  prm.refill = false;  // the rules alone
  OpenBoundaries<2> ob(prm);
  ob.add_zone(ch.zone(ParticleKind::inlet), ZoneValuesSource(ZoneValues{
                                                VelocityProfile::uniform(0.3), 0.0}));
  ob.add_zone(ch.zone(ParticleKind::outlet), ZoneValuesSource(ZoneValues{
                                                 VelocityProfile::uniform(0.3), 0.0}));
  const double m = kRho0 * ch.dp * ch.dp;
  const TaitEos eos = ch.eos();
  Particles<2> P;
  // 0: inlet buffer pushed across the threshold (d = -0.01 m)  -> fluid, replacement at -0.79
  P.add(Vec<2>(0.01, 0.05), Vec<2>(0.3, 0.0), kRho0, m, ParticleKind::inlet);
  // 1: fluid entering the outlet (d = 0.01 m)                   -> outlet buffer
  P.add(Vec<2>(0.51, 0.15), Vec<2>(0.3, 0.0), kRho0, m, ParticleKind::fluid);
  // 2: inlet buffer beyond the outer end (d = 0.85 > W = 0.8)  -> removed
  P.add(Vec<2>(-0.85, 0.05), Vec<2>(-0.3, 0.0), kRho0, m, ParticleKind::inlet);
  // 3: outlet buffer beyond the outer end                        -> removed
  P.add(Vec<2>(0.5 + 0.81, 0.05), Vec<2>(0.3, 0.0), kRho0, m, ParticleKind::outlet);
  // 4: outlet buffer pushed back into the fluid (flow reversal)  -> fluid, replacement at +0.8
  P.add(Vec<2>(0.49, 0.05), Vec<2>(-0.3, 0.0), kRho0, m, ParticleKind::outlet);
  // 5: fluid that skipped the inlet zone within one step          -> lost
  P.add(Vec<2>(-0.9, 0.05), Vec<2>(-0.3, 0.0), kRho0, m, ParticleKind::fluid);
  // 6: inlet buffer above the inlet surface (swl + eta = 0.2 m)   -> removed
  P.add(Vec<2>(-0.35, 0.25), Vec<2>(0.3, 0.0), kRho0, m, ParticleKind::inlet);
  // 7: fluid in the middle, 8: inlet buffer inside its zone         -> unchanged (8: values set)
  P.add(Vec<2>(0.25, 0.05), Vec<2>(0.0, 0.0), kRho0, m, ParticleKind::fluid);
  P.add(Vec<2>(-0.45, 0.05), Vec<2>(0.0, 0.0), kRho0, m, ParticleKind::inlet);
  // 9: a wall under the inlet zone                                 -> untouched
  P.add(Vec<2>(-0.45, -0.05), Vec<2>::Zero(), 1001.0, m, ParticleKind::wall);

  const OpenBoundaryStep s = ob.apply(P, 0.0);
  const OpenBoundaryCounts& c = s.counts;
  EXPECT_EQ(c.inflow, 2u);    // 0, 4
  EXPECT_EQ(c.outflow, 1u);   // 1
  EXPECT_EQ(c.removed, 3u);   // 2, 3, 6
  EXPECT_EQ(c.lost, 1u);      // 5
  EXPECT_EQ(c.created, 2u);   // replacements of 0 and 4
  EXPECT_EQ(s.zone[0].inflow, 1u);
  EXPECT_EQ(s.zone[1].inflow, 1u);
  EXPECT_EQ(s.zone[0].removed, 2u);
  EXPECT_EQ(s.zone[1].removed, 1u);
  EXPECT_DOUBLE_EQ(c.lost_kg, m);
  EXPECT_TRUE(s.layout_changed);
  EXPECT_DOUBLE_EQ(s.z_surface[0], ch.H);
  // Survivors in order (compaction keeps it): 0, 1, 4, 7, 8, 9, then the two replacements.
  ASSERT_EQ(P.size(), 8u);
  EXPECT_EQ(P.kind[0], ParticleKind::fluid);
  EXPECT_DOUBLE_EQ(P.pos[0].x(), 0.01);
  EXPECT_EQ(P.kind[1], ParticleKind::outlet);
  EXPECT_EQ(P.kind[2], ParticleKind::fluid);
  EXPECT_EQ(P.kind[3], ParticleKind::fluid);
  EXPECT_EQ(P.kind[4], ParticleKind::inlet);
  EXPECT_EQ(P.kind[5], ParticleKind::wall);
  EXPECT_EQ(P.rho[5], 1001.0);
  EXPECT_EQ(P.kind[6], ParticleKind::inlet);
  EXPECT_NEAR(P.pos[6].x(), 0.01 - 0.8, 1e-15);
  EXPECT_EQ(P.pos[6].y(), 0.05);
  EXPECT_EQ(P.kind[7], ParticleKind::outlet);
  EXPECT_NEAR(P.pos[7].x(), 0.49 + 0.8, 1e-15);
  // Imposed values on the inlet buffer particles: u, w = 0, hydrostatic density below z_s.
  for (std::size_t i : {4u, 6u}) {
    EXPECT_EQ(P.vel[i], Vec<2>(0.3, 0.0));
    EXPECT_DOUBLE_EQ(P.rho[i], hydrostatic_density(eos, kG, ch.H - P.pos[i].y()));
  }
  EXPECT_EQ(P.vel[1], Vec<2>(0.3, 0.0));  // outlet: u imposed too
  // The converted fluid particles keep their state.
  EXPECT_EQ(P.vel[0], Vec<2>(0.3, 0.0));
  EXPECT_EQ(P.vel[2], Vec<2>(-0.3, 0.0));
  EXPECT_EQ(ob.totals().inflow, 2u);
}

// After a flow reversal inside a zone its particles come back to where the replacements of those
// that crossed would go: a replacement on an occupied site (any particle within hole_radius) is
// skipped and counted, so buffer particles never stack (the 30-period flume gained 6 % of fluid
// mass and collapsed that way); a free site still gets its replacement.
TEST(OpenBoundaryConversion, ReplacementOnAnOccupiedSiteIsSkipped) {
  Channel ch;
  ch.dp = 0.1;
  OpenBoundaryParams<2> prm = ch.ob_params();
  prm.refill = false;
  OpenBoundaries<2> ob(prm);
  ob.add_zone(ch.zone(ParticleKind::inlet), ZoneValuesSource(ZoneValues{
                                                VelocityProfile::uniform(0.3), 0.0}));
  const double m = kRho0 * ch.dp * ch.dp;
  Particles<2> P;
  // 0 and 1 cross the threshold; their replacements go to x - W = -0.79 and -0.78. Particle 2
  // lies 0.5 dp from the second site (within hole_radius = 0.8 dp): that one is skipped.
  P.add(Vec<2>(0.01, 0.05), Vec<2>(0.3, 0.0), kRho0, m, ParticleKind::inlet);
  P.add(Vec<2>(0.02, 0.15), Vec<2>(0.3, 0.0), kRho0, m, ParticleKind::inlet);
  P.add(Vec<2>(-0.78 + 0.05, 0.15), Vec<2>(0.3, 0.0), kRho0, m, ParticleKind::inlet);
  const OpenBoundaryStep s = ob.apply(P, 0.0);
  EXPECT_EQ(s.counts.inflow, 2u);
  EXPECT_EQ(s.counts.created, 1u);
  EXPECT_EQ(s.counts.skipped, 1u);
  EXPECT_EQ(ob.totals().skipped, 1u);
  ASSERT_EQ(P.size(), 4u);
  EXPECT_NEAR(P.pos[3].x(), 0.01 - 0.8, 1e-15);
  EXPECT_EQ(P.pos[3].y(), 0.05);
}

// ---- (5) outlet extrapolation ----------------------------------------------------------------

TEST(OpenBoundaryExtrapolation, HydrostaticOutletDensityIsReproduced) {
  Channel ch;
  const TaitEos eos = ch.eos();
  OpenBoundaryParams<2> prm = ch.ob_params();
  OpenBoundaries<2> ob(prm);
  ob.add_zone(ch.zone(ParticleKind::outlet), ZoneValuesSource(ZoneValues{
                                                 VelocityProfile::uniform(0.0), 0.0}));
  Particles<2> P = ch.fill(0.0);
  const std::size_t n_before = P.size();
  ob.fill(P, 0.0);  // outlet buffer on the lattice below swl, densities extrapolated
  const std::size_t n_buffer = P.size() - n_before;
  EXPECT_EQ(n_buffer, 8u * 8u);

  CellList<2> cells(2.0 * ch.h(), ch.lower(), ch.upper());
  cells.build(P.pos);
  std::size_t first = 0, shepard = 0, none = 0;
  double err_first = 0.0, err_shepard = 0.0;  // max |rho - rho_exact| [kg/m^3]
  for (std::size_t i = n_before; i < P.size(); ++i) {
    GhostMethod m;
    const double rho =
        ob.extrapolated_density(P, cells, ob.zone(0), P.pos[i], ch.H, m);
    EXPECT_EQ(rho, P.rho[i]);  // what fill() set
    const double exact = hydrostatic_density(eos, kG, ch.H - P.pos[i].y());
    const double err = std::abs(rho - exact);
    if (m == GhostMethod::first_order) {
      ++first;
      err_first = std::max(err_first, err);
    } else if (m == GhostMethod::shepard) {
      ++shepard;
      err_shepard = std::max(err_shepard, err);
    } else {
      ++none;
    }
  }
  // The surface gauge on the still lattice (top row at H - dp/2): what surface_fit corrects.
  bool fallback = false;
  const double z_s = ob.zone_surface(P, 0, 0.0, fallback);
  const double gauge = z_s - prm.surface_fit_dp * ch.dp;
  const double d_rho = hydrostatic_density(eos, kG, ch.dp) - kRho0;  // one dp of head [kg/m^3]
  std::printf("outlet extrapolation: %zu first order (max error %.3e kg/m^3 = %.2e dp of head), "
              "%zu Shepard (max error %.3e kg/m^3 = %.2f dp of head), %zu none; surface gauge "
              "reads H %+.3f dp\n",
              first, err_first, err_first / d_rho, shepard, err_shepard, err_shepard / d_rho,
              none, (gauge - ch.H) / ch.dp);
  EXPECT_FALSE(fallback);
  EXPECT_EQ(none, 0u);
  EXPECT_EQ(first + shepard, n_buffer);
  EXPECT_GE(first, n_buffer - 8u);  // at most the top row falls back
  // Tait's rho(z) is linear to 1e-5 relative over 2h; the first-order path is exact for linear
  // fields, so what is left is the curvature.
  EXPECT_LT(err_first, 1e-2 * d_rho);  // measured 4.1e-3 dp of head (5.1e-3 kg/m^3)
  EXPECT_LT(err_shepard, 1.0 * d_rho);
  EXPECT_NEAR(gauge, ch.H + 0.26 * ch.dp, 0.05 * ch.dp);  // measured H + 0.260 dp
  EXPECT_NEAR(z_s, ch.H, 0.05 * ch.dp);                   // with surface_fit: on the face
  EXPECT_EQ(ob.extrapolation_totals().first_order, 0u);  // fill() does not count
}

// ---- (1), (2) solver runs ----------------------------------------------------------------------

struct RunResult {
  std::size_t fluid0 = 0, fluid_end = 0, fluid_min = 0, fluid_max = 0;
  std::size_t buffer0 = 0, buffer_end = 0;
  OpenBoundaryCounts totals;
  OpenBoundaryCounts late;  // over the second half of the run
  double late_seconds = 0.0;
  double p_mean = 0.0, p_exact = 0.0;
  double u_mean = 0.0;  // mass-weighted mean horizontal fluid velocity at the end [m/s]
  double eta_in = 0.0, eta_out = 0.0;  // wave gauges at the end [m]
  std::size_t steps = 0;
  double wall_seconds = 0.0;
  ExtrapolationCounts ex;
  Health worst;
};

RunResult run_channel(double U, double t_end) {
  Channel ch;
  OpenBoundaries<2> ob(ch.ob_params());
  const ZoneValues values{VelocityProfile::uniform(U), 0.0};
  ob.add_zone(ch.zone(ParticleKind::inlet), ZoneValuesSource(values));
  ob.add_zone(ch.zone(ParticleKind::outlet), ZoneValuesSource(values));
  Particles<2> P = ch.fill(U);
  ob.fill(P, 0.0);
  RunResult r;
  r.fluid0 = count_kind(P, ParticleKind::fluid);
  r.buffer0 = count_kind(P, ParticleKind::inlet) + count_kind(P, ParticleKind::outlet);
  r.fluid_min = r.fluid_max = r.fluid0;
  Solver<2> solver(std::move(P), ch.solver_config());

  const Vec<2> gauge(0.5 * ch.L, 0.5 * ch.H);
  r.p_exact = kRho0 * kG * (ch.H - gauge.y());
  double p_sum = 0.0;
  std::size_t p_n = 0;
  const double t_late = 0.5 * t_end;
  OpenBoundaryCounts at_late;
  bool late_started = false;
  const auto start = std::chrono::steady_clock::now();
  while (solver.time() < t_end) {
    solver.step();
    solver.edit_particles(
        [&ob](Particles<2>& Q, double t) { return ob.apply(Q, t).layout_changed; });
    const std::size_t nf = count_kind(solver.particles(), ParticleKind::fluid);
    r.fluid_min = std::min(r.fluid_min, nf);
    r.fluid_max = std::max(r.fluid_max, nf);
    if (solver.time() >= t_late) {
      if (!late_started) {
        late_started = true;
        at_late = ob.totals();
        r.late_seconds = t_end - solver.time();
      }
      if (solver.steps() % 10 == 0) {
        p_sum += solver.pressure_at(gauge);
        ++p_n;
      }
    }
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.late_seconds = solver.time() - (t_end - r.late_seconds);
  const OpenBoundaryCounts& tot = ob.totals();
  r.totals = tot;
  r.late.inflow = tot.inflow - at_late.inflow;
  r.late.outflow = tot.outflow - at_late.outflow;
  r.late.created = tot.created - at_late.created;
  r.late.removed = tot.removed - at_late.removed;
  r.p_mean = p_sum / static_cast<double>(p_n);
  const Particles<2>& Q = solver.particles();
  r.fluid_end = count_kind(Q, ParticleKind::fluid);
  r.buffer_end = count_kind(Q, ParticleKind::inlet) + count_kind(Q, ParticleKind::outlet);
  double mu = 0.0, m = 0.0;
  for (std::size_t i = 0; i < Q.size(); ++i) {
    if (Q.kind[i] != ParticleKind::fluid) continue;
    mu += Q.mass[i] * Q.vel[i].x();
    m += Q.mass[i];
  }
  r.u_mean = mu / m;
  const std::vector<double> eta =
      measure_eta(Q, ob.gauge_positions(8.0 * ob.params().dp), ob.params(), 0.0, ch.z_top);
  r.eta_in = eta[0];
  r.eta_out = eta[1];
  for (std::size_t k = 0; k < 2; ++k) {
    const OpenBoundaryCounts& z = ob.zone_totals(k);
    std::printf("  zone %zu: inflow %zu, outflow %zu, created %zu, removed %zu, lost %zu\n", k,
                z.inflow, z.outflow, z.created, z.removed, z.lost);
  }
  r.steps = solver.steps();
  r.ex = ob.extrapolation_totals();
  r.worst = solver.worst_health();
  std::printf(
      "channel U = %.2f m/s, t = %.2f s, %zu steps, %.2f s wall\n"
      "  fluid %zu -> %zu (min %zu, max %zu); buffer %zu -> %zu\n"
      "  totals: inflow %zu, outflow %zu, created %zu, removed %zu, lost %zu\n"
      "  second half (%.3f s): inflow %zu (%.2f /s), outflow %zu (%.2f /s), created %zu, "
      "removed %zu; expected U H / dp^2 = %.2f /s\n"
      "  p(mid-depth) mean %.2f Pa vs %.2f (%+.3f %%); mean fluid u %.4f m/s; eta at WG_in "
      "%+.4f m, WG_out %+.4f m\n"
      "  outlet extrapolation: first order %zu, Shepard %zu, none %zu, surface fallback %zu; "
      "worst health: left %zu, bad rho %zu, excluded %zu\n",
      U, solver.time(), r.steps, r.wall_seconds, r.fluid0, r.fluid_end, r.fluid_min, r.fluid_max,
      r.buffer0, r.buffer_end, tot.inflow, tot.outflow, tot.created, tot.removed, tot.lost,
      r.late_seconds, r.late.inflow, r.late.inflow / r.late_seconds, r.late.outflow,
      r.late.outflow / r.late_seconds, r.late.created, r.late.removed, U * ch.H / (ch.dp * ch.dp),
      r.p_mean, r.p_exact, 100.0 * (r.p_mean - r.p_exact) / r.p_exact, r.u_mean, r.eta_in,
      r.eta_out, r.ex.first_order, r.ex.shepard, r.ex.none, r.ex.surface_fallback,
      r.worst.left_domain, r.worst.bad_density, r.worst.excluded);
  return r;
}

void expect_bookkeeping_closes(const RunResult& r) {
  // In particles, exactly.
  EXPECT_EQ(r.fluid_end + r.totals.outflow + r.totals.lost, r.fluid0 + r.totals.inflow);
  EXPECT_EQ(r.buffer_end + r.totals.inflow + r.totals.removed,
            r.buffer0 + r.totals.outflow + r.totals.created);
  EXPECT_EQ(r.worst.excluded, 0u);
}

TEST(OpenBoundaryChannel, StillWaterStaysStill) {
  const RunResult r = run_channel(0.0, 1.0);
  expect_bookkeeping_closes(r);
  EXPECT_LT(std::abs(r.p_mean - r.p_exact), 0.02 * r.p_exact);  // measured +0.78 % (+0.54 % with
  // fluid-buffer pairs as fluid-boundary ones, before 2026-12-22)
  EXPECT_LE(r.fluid_max - r.fluid_min, 4u);  // measured 1: one fluid particle into the inlet
  const std::size_t churn = r.totals.created + r.totals.removed + r.totals.inflow +
                            r.totals.outflow + r.totals.lost;
  EXPECT_LE(churn, 8u);  // measured 1
  EXPECT_LT(std::abs(r.u_mean), 0.01);
  EXPECT_LT(std::abs(r.eta_in), 0.25 * 0.025);
  EXPECT_LT(std::abs(r.eta_out), 0.25 * 0.025);
  EXPECT_EQ(r.worst.left_domain, 0u);
  EXPECT_EQ(r.worst.bad_density, 0u);
}

TEST(OpenBoundaryChannel, UniformCurrentFlowsThrough) {
  const double U = 0.1;  // [m/s]
  const RunResult r = run_channel(U, 1.5);
  expect_bookkeeping_closes(r);
  const double expected = U * 0.2 / (0.025 * 0.025);  // particles per second
  const double in_rate = r.late.inflow / r.late_seconds;
  const double out_rate = r.late.outflow / r.late_seconds;
  EXPECT_NEAR(in_rate, expected, 0.05 * expected);   // measured 32.01 /s for 32
  EXPECT_NEAR(out_rate, in_rate, 0.10 * expected);   // measured 32.01 /s (24 and 24)
  EXPECT_LT(std::abs(static_cast<double>(r.fluid_end) - static_cast<double>(r.fluid0)),
            0.02 * static_cast<double>(r.fluid0));
  EXPECT_NEAR(r.u_mean, U, 0.03 * U);  // measured 0.0984 m/s (0.1006 before 2026-12-22)
  EXPECT_LT(std::abs(r.p_mean - r.p_exact), 0.02 * r.p_exact);  // measured +1.17 % (+0.95 % before)
  EXPECT_EQ(r.worst.left_domain, 0u);
  EXPECT_EQ(r.worst.bad_density, 0u);
}

}  // namespace
}  // namespace wavebroker::sph
