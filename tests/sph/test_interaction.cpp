// Particle interaction of the SPH core (sph_client/sph/interaction.hpp): momentum (paper eq. 5),
// artificial viscosity (eq. 6), continuity (eq. 7) and delta-SPH (eq. 9) on particle lattices,
// against analytic fields, exact invariants (still water, rigid translation, momentum), a
// brute-force O(N^2) oracle written from the paper's equations (compute_rates evaluates each pair
// once and adds it to both particles) and across OpenMP thread counts; the fast evaluations
// (WholePower, HydrostaticSeries) against std::pow.
//
// Numbers: dp = 0.01 m and h = 2 dp are the paper's 2-D case (section 4, table 2); rho0 =
// 1000 kg/m^3, gamma = 7, alpha = 0.01 and delta = 0.1 the paper's values (section 2); c0 =
// 20 sqrt(g H) is DualSPHysics' default coefsound = 20 (shared/notes/dualsphysics.md section 2).
// Tolerances marked "measured" were set a few times above the value this test printed.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "sph_client/sph/cell_list.hpp"
#include "sph_client/sph/interaction.hpp"
#include "sph_client/sph/parallel.hpp"
#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/tait_eos.hpp"
#include "sph_client/sph/wendland_kernel.hpp"

namespace wavebroker::sph {
namespace {

constexpr double kDp = 0.01;        // particle spacing [m], paper section 4
constexpr double kH = 2.0 * kDp;    // smoothing length [m], h/dp = 2 (paper table 2)
constexpr double kRho0 = 1000.0;    // [kg/m^3], paper section 2.2
constexpr double kG = 9.81;         // [m/s^2]
constexpr double kMass2 = kRho0 * kDp * kDp;         // 2-D particle mass [kg/m]
constexpr double kMass3 = kRho0 * kDp * kDp * kDp;   // 3-D particle mass [kg]

TaitEos eos_for_depth(double depth) {
  TaitEos eos;
  eos.rho0 = kRho0;
  eos.gamma = 7.0;
  eos.c0 = speed_of_sound(20.0, kG, depth);  // coefsound 20
  return eos;
}

template <int D>
InteractionParams<D> params(double depth, bool gravity) {
  InteractionParams<D> prm;
  prm.eos = eos_for_depth(depth);
  prm.h = kH;
  prm.viscosity.alpha = 0.01;
  prm.delta_sph.delta = 0.1;
  prm.gravity = Vec<D>::Zero();
  if (gravity) prm.gravity[D - 1] = -kG;
  return prm;
}

// nx x nz lattice at (i dp, k dp), density rho0, at rest.
Particles<2> lattice2(int nx, int nz, ParticleKind kind = ParticleKind::fluid) {
  Particles<2> P;
  for (int i = 0; i < nx; ++i)
    for (int k = 0; k < nz; ++k)
      P.add(Vec<2>(i * kDp, k * kDp), Vec<2>::Zero(), kRho0, kMass2, kind);
  return P;
}

Particles<3> lattice3(int n) {
  Particles<3> P;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        P.add(Vec<3>(i * kDp, j * kDp, k * kDp), Vec<3>::Zero(), kRho0, kMass3,
              ParticleKind::fluid);
  return P;
}

// Moves every particle by up to +-frac dp in each coordinate (seeded).
template <int D>
void perturb(Particles<D>& P, double frac, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-frac * kDp, frac * kDp);
  for (auto& x : P.pos)
    for (int d = 0; d < D; ++d) x[d] += u(rng);
}

template <int D>
CellList<D> cells_for(const Particles<D>& P, double h) {
  Vec<D> lo = P.pos.front(), hi = P.pos.front();
  for (const auto& x : P.pos) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  CellList<D> cells(2.0 * h, lo, hi);
  cells.build(P.pos);
  return cells;
}

template <int D>
Rates<D> rates_of(const Particles<D>& P, const InteractionParams<D>& prm) {
  const CellList<D> cells = cells_for(P, prm.h);
  Rates<D> r;
  compute_rates(P, cells, prm, r);
  return r;
}

// Brute-force oracle: every pair (a, b) within 2h, written out from the paper's eqs. (5)-(7) and
// (9) and the rules of interaction.hpp, without the cell list and without the product's equation
// functions (only the kernel, tested on its own in test_kernel_eos.cpp).
template <int D>
Rates<D> brute_force(const Particles<D>& P, const InteractionParams<D>& prm) {
  const WendlandKernel<D> W{prm.h};
  const TaitEos& eos = prm.eos;
  const double h = prm.h, c0 = eos.c0, eta2 = 0.01 * h * h;
  const std::size_t n = P.size();
  Rates<D> out;
  out.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    const bool fa = P.kind[a] == ParticleKind::fluid, body_a = P.kind[a] == ParticleKind::body;
    double ddt = 0.0;
    bool near_wall = false;
    for (std::size_t b = 0; b < n; ++b) {
      if (b == a) continue;
      const Vec<D> rab = P.pos[a] - P.pos[b];
      const double r2 = rab.squaredNorm();
      if (!(r2 < 4.0 * h * h)) continue;
      const bool fb = P.kind[b] == ParticleKind::fluid;
      if (!fa && !fb) continue;  // boundary-boundary
      const bool fluid_pair = fa && (fb || is_buffer(P.kind[b]));  // a buffer counts as fluid
      const double r = std::sqrt(r2), F = W.grad_factor(r);
      const Vec<D> vab = P.vel[a] - P.vel[b];
      const double vr = vab.dot(rab);
      out.max_visc = std::max(out.max_visc, std::abs(vr) / (r2 + eta2));
      out.drho[a] += P.mass[b] * F * vr;  // eq. (7)
      if (!fa && !body_a) continue;
      const double alpha = prm.viscosity.alpha * (fluid_pair ? 1.0 : prm.visco_bound_factor);
      const double mu = h * vr / (r2 + eta2);
      const double Pi = vr < 0.0 ? -alpha * c0 * mu / (0.5 * (P.rho[a] + P.rho[b])) : 0.0;  // (6)
      const double bracket = P.p[a] / (P.rho[a] * P.rho[a]) + P.p[b] / (P.rho[b] * P.rho[b]) + Pi;
      out.acc[a] -= P.mass[b] * bracket * F * rab;  // eq. (5)
      if (!fa) continue;
      if (!fluid_pair) {
        near_wall = true;
        continue;
      }
      double psi = P.rho[b] - P.rho[a];  // eq. (9), Molteni-Colagrossi
      if (prm.delta_sph.form == DeltaSph::Form::fourtakas) {
        psi -= eos.rho0 * (std::pow(1.0 - eos.rho0 * prm.gravity.dot(rab) / eos.B(),
                                    1.0 / eos.gamma) - 1.0);
      }
      ddt += 2.0 * prm.delta_sph.delta * h * c0 * psi * (-F) * P.mass[b] / P.rho[b];
    }
    if (fa) {
      out.acc[a] += prm.gravity;
      if (!near_wall) out.drho[a] += ddt;
    } else if (!body_a) {
      out.acc[a] = Vec<D>::Zero();
    }
  }
  return out;
}

// Lattice index helpers for lattice2(nx, nz): particle (i, k) is i nz + k.
std::size_t idx(int i, int k, int nz) { return static_cast<std::size_t>(i * nz + k); }

// ---------------------------------------------------------------------------------------------
// Equation structs on single pairs.

TEST(InteractionEquations, ViscosityOnlyForApproachingPairs) {
  const MonaghanViscosity visc{0.01, 0.01};
  const double h = kH, c0 = 30.0, rho = 1000.0;
  const double r2 = kDp * kDp;
  const double coef = visc.coefficient(1.0, h, c0);
  EXPECT_DOUBLE_EQ(coef, -2.0 * 0.01 * h * c0);
  EXPECT_DOUBLE_EQ(visc.coefficient(0.5, h, c0), 0.5 * coef);  // visco_bound_factor
  // v_ab . r_ab = -0.1 m/s * 0.01 m: Pi = -alpha c h vr / ((r^2 + 0.01 h^2) rho), by hand
  // 0.01 * 30 * 0.02 * 1e-3 / ((1e-4 + 4e-6) * 1000) = 5.769230769e-5 m^5/(kg s^2).
  const auto Pi = [&](double vr) {
    return MonaghanViscosity::Pi(coef, MonaghanViscosity::rate(vr, r2, visc.eta2(h)), 2.0 * rho);
  };
  EXPECT_NEAR(Pi(-1e-3), 6e-6 / 1.04e-1, 1e-18);
  EXPECT_GT(Pi(-1e-3), 0.0);
  EXPECT_EQ(Pi(+1e-3), 0.0);  // receding
  EXPECT_EQ(Pi(0.0), 0.0);    // sliding past
  EXPECT_DOUBLE_EQ(visc.eta2(h), 0.01 * h * h);
}

TEST(InteractionEquations, DeltaSphIsDiffusiveAndFourtakasRemovesHydrostatics) {
  const TaitEos eos = eos_for_depth(0.3);
  const WendlandKernel<2> W{kH};
  const DeltaSph ddt;
  // Denser neighbour: the diffusive term raises rho_a (F < 0, psi > 0).
  const double F = W.grad_factor(kDp);
  ASSERT_LT(F, 0.0);
  const double weight = ddt.coefficient(kH, eos.c0) * (-F);
  EXPECT_DOUBLE_EQ(ddt.coefficient(kH, eos.c0), 2.0 * 0.1 * kH * eos.c0);
  EXPECT_GT(DeltaSph::pair(weight, 1001.0 - 1000.0, kDp * kDp), 0.0);
  // Fourtakas: a neighbour b one dp below a surface particle a (rho_a = rho0) with exactly the
  // hydrostatic density difference: rho_b - rho_a equals rho_ba^H up to round-off.
  const Vec<2> g(0.0, -kG), r_ab(0.0, kDp);
  const double rho_b = hydrostatic_density(eos, kG, kDp);
  EXPECT_NEAR(rho_b - kRho0 - DeltaSph::hydrostatic_difference(eos, g.dot(r_ab)), 0.0, 1e-12);
  EXPECT_GT(rho_b - kRho0, 1e-3);  // the difference Molteni-Colagrossi would diffuse
}

TEST(InteractionEquations, UpdatePressureIsTheEos) {
  // gamma = 7 goes through WholePower: equal to eos.pressure (std::pow) within the bound
  // gamma 2^-52 B (rho/rho0)^gamma that WholePower documents (plus the rounding of p itself);
  // gamma = 7.5 through std::pow: bit for bit.
  Particles<2> P = lattice2(5, 5);
  for (std::size_t a = 0; a < P.size(); ++a) P.rho[a] = 995.0 + 0.5 * static_cast<double>(a);
  TaitEos eos = eos_for_depth(0.3);
  update_pressure(P, eos);
  double worst = 0.0;
  for (std::size_t a = 0; a < P.size(); ++a) {
    const double ref = eos.pressure(P.rho[a]);
    const double bound = (7.0 * 0x1p-52) * eos.B() * std::pow(P.rho[a] / kRho0, 7.0) +
                         0x1p-52 * std::abs(ref);
    EXPECT_NEAR(P.p[a], ref, bound) << a;
    worst = std::max(worst, std::abs(P.p[a] - ref) / bound);
  }
  std::printf("update_pressure: worst |p - p_pow| = %.2f of the bound\n", worst);
  eos.gamma = 7.5;
  update_pressure(P, eos);
  for (std::size_t a = 0; a < P.size(); ++a) EXPECT_EQ(P.p[a], eos.pressure(P.rho[a]));
}

TEST(InteractionEquations, WholePowerMatchesStdPow) {
  EXPECT_EQ(WholePower::exponent_of(7.0), 7);
  EXPECT_EQ(WholePower::exponent_of(1.0), 1);
  EXPECT_EQ(WholePower::exponent_of(7.5), 0);
  EXPECT_EQ(WholePower::exponent_of(0.5), 0);
  EXPECT_EQ(WholePower::exponent_of(17.0), 0);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0.5, 1.5);  // rho/rho0 far beyond any run's range
  double worst = 0.0;
  for (int n = 1; n <= 16; ++n) {
    for (int t = 0; t < 2000; ++t) {
      const double x = u(rng);
      const double ref = std::pow(x, n);  // glibc pow: correctly rounded in practice
      const double rel = std::abs(WholePower::of(x, n) / ref - 1.0);
      EXPECT_LE(rel, n * 0x1p-52) << "x = " << x << ", n = " << n;
      worst = std::max(worst, rel / (n * 0x1p-52));
    }
  }
  std::printf("WholePower: worst relative error %.2f of n 2^-52\n", worst);
}

// rho0 ((1 + x)^(1/gamma) - 1) in long double, as the reference for HydrostaticSeries.
long double hydrostatic_ref(const TaitEos& eos, double g_dot_r) {
  const long double x = -static_cast<long double>(eos.rho0) * g_dot_r / eos.B();
  return static_cast<long double>(eos.rho0) * std::expm1(std::log1p(x) / eos.gamma);
}

TEST(InteractionEquations, HydrostaticSeriesMatchesTheExactFormWithoutPow) {
  // The three regimes: K = 8 (the dam break), K = 16 and the std::pow fallback, chosen from the
  // largest |x| = rho0 |g| 2h / B of the case.
  struct Case {
    double c0;
    int order;
  };
  const Case cases[] = {{88.6, 8}, {28.0, 8}, {10.0, 16}, {5.0, 0}};
  for (const Case& cs : cases) {
    TaitEos eos;
    eos.rho0 = kRho0;
    eos.c0 = cs.c0;
    const double y_max = kG * 2.0 * kH;
    const HydrostaticSeries series(eos, y_max);
    EXPECT_EQ(series.order(), cs.order) << "c0 " << cs.c0;
    std::mt19937 rng(22);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double worst_ref = 0.0, worst_pow = 0.0;
    for (int t = 0; t < 4000; ++t) {
      // Uniform in [-y_max, y_max], and log-spaced down to 1e-12 y_max (nearly level pairs).
      const double tiny = std::copysign(std::pow(10.0, -12.0 * std::abs(u(rng))), u(rng));
      const double y = t % 2 ? y_max * u(rng) : y_max * tiny;
      double h_ab = 0.0, h_ba = 0.0;
      if (cs.order == 8) series.both<8>(y, h_ab, h_ba);
      if (cs.order == 16) series.both<16>(y, h_ab, h_ba);
      if (cs.order == 0) series.both_pow(y, h_ab, h_ba);
      EXPECT_EQ(h_ab, series(y));
      for (double sign : {1.0, -1.0}) {
        const double got = sign > 0 ? h_ab : h_ba;
        const long double ref = hydrostatic_ref(eos, sign * y);
        const double pow_form = DeltaSph::hydrostatic_difference(eos, sign * y);
        if (cs.order != 0) {
          // Series: the roundings of x = (-rho0/B) y, of the multiply-adds and of rho0 times the
          // sum, about 3 ulp (the truncation error is < 1e-20, header).
          const double rel = static_cast<double>(std::abs((got - ref) / ref));
          EXPECT_LE(rel, 1e-15) << "y = " << sign * y;
          worst_ref = std::max(worst_ref, rel);
        }
        // Against the std::pow form: within that form's own rounding, rho0 2^-52 absolute (it
        // rounds 1 + x and cancels the 1), plus 1e-15 relative.
        const double diff = std::abs(got - pow_form);
        EXPECT_LE(diff, eos.rho0 * 0x1p-52 + 1e-15 * std::abs(pow_form)) << "y = " << sign * y;
        worst_pow = std::max(worst_pow, diff / (eos.rho0 * 0x1p-52));
      }
    }
    std::printf(
        "hydrostatic series c0 = %.1f m/s (K = %d): worst relative error vs long double %.2e, "
        "|series - pow form| <= %.2f rho0 2^-52\n",
        cs.c0, cs.order, worst_ref, worst_pow);
  }
  // Level pairs: exactly zero, as the pow form.
  TaitEos eos = eos_for_depth(2.0);
  const HydrostaticSeries series(eos, kG * 2.0 * kH);
  EXPECT_EQ(series(0.0), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Momentum equation against a linear pressure field.

TEST(Interaction, LinearPressureFieldBalancesGravityInTheInterior) {
  const int nx = 30, nz = 30;
  Particles<2> P = lattice2(nx, nz);
  const double H = (nz - 1) * kDp;  // surface at the top row [m]
  for (std::size_t a = 0; a < P.size(); ++a) P.p[a] = kRho0 * kG * (H - P.pos[a][1]);
  auto prm = params<2>(H, true);
  const Rates<2> with_g = rates_of(P, prm);
  prm.gravity.setZero();
  const Rates<2> without_g = rates_of(P, prm);

  // Interior: full kernel support, 2h = 4 dp from every edge.
  double err_g = 0.0, err_0 = 0.0;
  for (int i = 4; i < nx - 4; ++i)
    for (int k = 4; k < nz - 4; ++k) {
      const std::size_t a = idx(i, k, nz);
      err_g = std::max(err_g, with_g.acc[a].norm());
      err_0 = std::max(err_0, (without_g.acc[a] - Vec<2>(0.0, kG)).norm());
      EXPECT_EQ(with_g.drho[a], 0.0);
    }
  // The symmetric gradient of a linear field on a lattice: sum_b V_b nabla_a W_ab = 0 by
  // symmetry, so acc_z (g off) = g M_zz with the lattice kernel moment
  // M_zz = -sum_b V_b z_ab (nabla_a W_ab)_z, 1 in the continuum (the O(kernel-sum) error).
  const WendlandKernel<2> W{kH};
  double M_zz = 0.0;
  for (int i = -4; i <= 4; ++i)
    for (int k = -4; k <= 4; ++k) {
      const Vec<2> r(i * kDp, k * kDp);
      M_zz -= kDp * kDp * r[1] * W.grad(r, r.norm())[1];
    }
  std::printf(
      "linear p: max |acc| (g on) = %.3e, max |acc - (0, g)| (g off) = %.3e m/s^2; "
      "g |M_zz - 1| = %.3e\n",
      err_g, err_0, kG * std::abs(M_zz - 1.0));
  EXPECT_NEAR(err_0, kG * std::abs(M_zz - 1.0), 1e-9 * kG);
  EXPECT_LT(err_g, 2e-3 * kG);  // measured 8.0e-4 g
  EXPECT_NEAR(err_g, err_0, 1e-12);  // the same error: gravity only adds g
}

// ---------------------------------------------------------------------------------------------
// Exact invariants.

TEST(Interaction, StillUniformWaterHasNoRatesBesidesGravity) {
  Particles<2> P = lattice2(20, 20);
  perturb(P, 0.2, 1);
  for (std::size_t a = 0; a < P.size(); ++a)
    if (P.pos[a][1] < 2.5 * kDp) P.kind[a] = ParticleKind::wall;
  // Molteni-Colagrossi with gravity; Fourtakas without (with gravity its psi_ab = -rho_ba^H is
  // not 0 for a uniform density: it diffuses towards the hydrostatic field, see below).
  for (auto form : {DeltaSph::Form::molteni_colagrossi, DeltaSph::Form::fourtakas}) {
    auto prm = params<2>(0.2, form == DeltaSph::Form::molteni_colagrossi);
    prm.delta_sph.form = form;
    update_pressure(P, prm.eos);  // rho = rho0: p = 0 exactly
    const Rates<2> r = rates_of(P, prm);
    for (std::size_t a = 0; a < P.size(); ++a) {
      const bool fluid = P.kind[a] == ParticleKind::fluid;
      EXPECT_EQ(r.drho[a], 0.0) << a;
      EXPECT_EQ(r.acc[a], fluid ? prm.gravity : Vec<2>::Zero()) << a;
    }
    EXPECT_EQ(r.max_visc, 0.0);
  }
}

TEST(Interaction, RigidTranslationChangesNothing) {
  Particles<2> P = lattice2(20, 20);
  perturb(P, 0.2, 2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  for (auto& rho : P.rho) rho = kRho0 + u(rng);  // up to 1 % compressed
  auto prm = params<2>(0.2, true);
  prm.delta_sph.delta = 0.0;  // the density diffusion acts on rho, not on v
  update_pressure(P, prm.eos);
  const Rates<2> at_rest = rates_of(P, prm);
  for (auto& v : P.vel) v = Vec<2>(0.37, -0.21);
  const Rates<2> moving = rates_of(P, prm);
  for (std::size_t a = 0; a < P.size(); ++a) {
    EXPECT_EQ(moving.drho[a], 0.0) << a;          // v_ab = 0 exactly
    EXPECT_EQ(moving.acc[a], at_rest.acc[a]) << a;  // no viscous force, bit for bit
  }
  EXPECT_EQ(moving.max_visc, 0.0);
}

template <int D>
void check_momentum_conservation(Particles<D> P, unsigned seed, double* rel_out) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uv(-0.2, 0.2), ur(-10.0, 10.0);
  for (auto& v : P.vel)
    for (int d = 0; d < D; ++d) v[d] = uv(rng);
  for (auto& rho : P.rho) rho = kRho0 + ur(rng);
  auto prm = params<D>(0.2, false);
  prm.viscosity.alpha = 0.1;  // a larger alpha so the viscous pair terms are not negligible
  update_pressure(P, prm.eos);
  const Rates<D> r = rates_of(P, prm);
  Vec<D> sum = Vec<D>::Zero();
  double scale = 0.0;
  for (std::size_t a = 0; a < P.size(); ++a) {
    sum += P.mass[a] * r.acc[a];
    scale += P.mass[a] * r.acc[a].norm();
  }
  ASSERT_GT(scale, 0.0);
  *rel_out = sum.norm() / scale;
}

TEST(Interaction, MomentumIsConservedPairwise) {
  Particles<2> P2 = lattice2(20, 20);
  perturb(P2, 0.3, 4);
  double rel2 = 0.0, rel3 = 0.0;
  check_momentum_conservation(P2, 5, &rel2);
  Particles<3> P3 = lattice3(9);
  perturb(P3, 0.3, 6);
  check_momentum_conservation(P3, 7, &rel3);
  std::printf("momentum: |sum m a| / sum |m a| = %.2e (2-D), %.2e (3-D)\n", rel2, rel3);
  EXPECT_LT(rel2, 1e-13);  // round-off (measured ~1e-16)
  EXPECT_LT(rel3, 1e-13);
}

// ---------------------------------------------------------------------------------------------
// Artificial viscosity.

TEST(Interaction, ViscosityActsOnlyOnApproachingPairsAndDissipates) {
  const int n = 20;
  Particles<2> P = lattice2(n, n);
  perturb(P, 0.2, 8);
  auto prm = params<2>(0.2, false);
  prm.delta_sph.delta = 0.0;
  update_pressure(P, prm.eos);  // rho = rho0: p = 0, so acc is the viscous part alone
  const Vec<2> centre(0.5 * (n - 1) * kDp, 0.5 * (n - 1) * kDp);
  const double k = 2.0;  // strain rate [1/s]

  auto power = [&](const Rates<2>& r) {  // d/dt sum 1/2 m v^2 [W/m]
    double s = 0.0;
    for (std::size_t a = 0; a < P.size(); ++a) s += P.mass[a] * P.vel[a].dot(r.acc[a]);
    return s;
  };

  // Diverging flow v = k (x - c): every pair recedes, no viscous force at all.
  for (std::size_t a = 0; a < P.size(); ++a) P.vel[a] = k * (P.pos[a] - centre);
  const Rates<2> diverging = rates_of(P, prm);
  for (std::size_t a = 0; a < P.size(); ++a) EXPECT_EQ(diverging.acc[a], Vec<2>::Zero()) << a;

  // Converging flow v = -k (x - c): every pair approaches, kinetic energy decreases.
  for (std::size_t a = 0; a < P.size(); ++a) P.vel[a] = -k * (P.pos[a] - centre);
  const Rates<2> converging = rates_of(P, prm);
  const double p_conv = power(converging);
  // Random velocities: only the approaching pairs act, and still only dissipate.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uv(-0.1, 0.1);
  for (auto& v : P.vel) v = Vec<2>(uv(rng), uv(rng));
  const Rates<2> random = rates_of(P, prm);
  const double p_rand = power(random);
  std::printf("viscous power: converging %.3e W/m, random %.3e W/m\n", p_conv, p_rand);
  EXPECT_LT(p_conv, 0.0);
  EXPECT_LT(p_rand, 0.0);
  // The dt term equals k (v_ab . r_ab = -k r^2) times r^2 / (r^2 + eta^2) < 1.
  EXPECT_LT(converging.max_visc, k);
  EXPECT_GT(converging.max_visc, 0.9 * k);
}

// ---------------------------------------------------------------------------------------------
// Delta-SPH.

TEST(Interaction, DeltaSphSmoothsADensityBump) {
  const int n = 15;
  Particles<2> P = lattice2(n, n);
  const std::size_t c = idx(7, 7, n);
  P.rho[c] += 1.0;
  auto prm = params<2>(0.2, false);
  prm.viscosity.alpha = 0.0;
  update_pressure(P, prm.eos);
  const Rates<2> r = rates_of(P, prm);  // v = 0: drho is the diffusion alone
  EXPECT_LT(r.drho[c], 0.0);
  EXPECT_GT(r.drho[idx(8, 7, n)], 0.0);
  // Pairwise antisymmetric in V_a D_a (psi_ab = -psi_ba): the volume-weighted sum vanishes.
  double sum = 0.0;
  for (std::size_t a = 0; a < P.size(); ++a) sum += P.mass[a] / P.rho[a] * r.drho[a];
  EXPECT_NEAR(sum, 0.0, 1e-12 * std::abs(r.drho[c]) * kDp * kDp);
}

TEST(Interaction, FourtakasKeepsAHydrostaticColumnStill) {
  const int nx = 20, nz = 40;
  Particles<2> P = lattice2(nx, nz);
  const double H = (nz - 1) * kDp;  // free surface at the top row [m]
  auto prm = params<2>(H, true);
  prm.viscosity.alpha = 0.0;
  for (std::size_t a = 0; a < P.size(); ++a)
    P.rho[a] = hydrostatic_density(prm.eos, kG, H - P.pos[a][1]);
  update_pressure(P, prm.eos);

  prm.delta_sph.form = DeltaSph::Form::molteni_colagrossi;
  const Rates<2> mc = rates_of(P, prm);
  prm.delta_sph.form = DeltaSph::Form::fourtakas;
  const Rates<2> ft = rates_of(P, prm);

  // v = 0: drho is the diffusion term alone.
  double mc_max = 0.0, ft_max = 0.0, mc_interior = 0.0, ft_top = 0.0;
  for (int i = 0; i < nx; ++i)
    for (int k = 0; k < nz; ++k) {
      const std::size_t a = idx(i, k, nz);
      mc_max = std::max(mc_max, std::abs(mc.drho[a]));
      ft_max = std::max(ft_max, std::abs(ft.drho[a]));
      if (i >= 4 && i < nx - 4 && k >= 4 && k < nz - 4)
        mc_interior = std::max(mc_interior, std::abs(mc.drho[a]));
      if (k >= nz - 4) ft_top = std::max(ft_top, std::abs(ft.drho[a]));
    }
  // Molteni-Colagrossi: a free-surface particle sees only denser particles below it.
  EXPECT_GT(mc.drho[idx(nx / 2, nz - 1, nz)], 0.0);
  std::printf(
      "hydrostatic column: max |drho| Molteni-Colagrossi %.3e (interior %.3e), Fourtakas %.3e "
      "(top 4 rows %.3e) kg/(m^3 s); ratio %.3e\n",
      mc_max, mc_interior, ft_max, ft_top, ft_max / mc_max);
  // Measured: Molteni-Colagrossi 34.2 kg/(m^3 s) at the surface (3.4 % of rho0 per second);
  // Fourtakas 0.50 kg/(m^3 s), ratio 1.5e-2 = (1 - 1/gamma) rho0 g H / B (at the bottom edge,
  // see DeltaSph), 5.4e-3 in the top rows; Molteni-Colagrossi with full support 2.6e-2.
  EXPECT_GT(mc_max, 10.0);
  EXPECT_LT(ft_max, 0.03 * mc_max);
  EXPECT_LT(ft_top, 1e-3 * mc_max);       // exact where rho_a = rho0 (the surface)
  EXPECT_LT(mc_interior, 3e-3 * mc_max);  // full support: only the curvature of rho(z)
}

// ---------------------------------------------------------------------------------------------
// Dynamic boundary particles, the brute-force oracle, threads.

// A fluid block over five rows of wall particles, some of them moving (a piston-like strip),
// random fluid velocities and densities.
Particles<2> wall_case(unsigned seed) {
  const int nx = 24, nz = 20;
  Particles<2> P = lattice2(nx, nz);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uv(-0.2, 0.2), ur(0.0, 8.0), ux(-0.25, 0.25);
  for (std::size_t a = 0; a < P.size(); ++a) {
    if (P.pos[a][1] < 4.5 * kDp) {
      P.kind[a] = ParticleKind::wall;
      P.rho[a] = kRho0 + ur(rng);
      if (P.pos[a][0] < 6.5 * kDp) P.vel[a] = Vec<2>(0.3, 0.0);  // prescribed motion
    } else {
      P.pos[a] += Vec<2>(ux(rng), ux(rng)) * kDp;
      P.vel[a] = Vec<2>(uv(rng), uv(rng));
      P.rho[a] = kRho0 + ur(rng);
    }
  }
  return P;
}

// The fluid of wall_case in columns x < 4.5 dp as inlet and x > 19.5 dp as outlet buffer
// particles (open_boundary.hpp), as next to a zone's threshold.
void mark_buffers(Particles<2>& P) {
  for (std::size_t a = 0; a < P.size(); ++a) {
    if (P.kind[a] != ParticleKind::fluid) continue;
    if (P.pos[a][0] < 4.5 * kDp) P.kind[a] = ParticleKind::inlet;
    if (P.pos[a][0] > 19.5 * kDp) P.kind[a] = ParticleKind::outlet;
  }
}

// Body particles (rigid_body.hpp) get the pair terms of their fluid neighbours: without gravity
// the fluid's momentum change and the bodies' sum of m a cancel to round-off, so the force
// rigid_body.hpp sums is the reaction of what the body does to the fluid.
TEST(Interaction, BodyParticlesFeelTheReactionOfTheFluid) {
  Particles<2> P = wall_case(21);
  for (std::size_t a = 0; a < P.size(); ++a) {
    if (P.kind[a] == ParticleKind::wall && P.pos[a][0] > 10.5 * kDp) P.kind[a] = ParticleKind::body;
  }
  auto prm = params<2>(0.2, false);
  update_pressure(P, prm.eos);
  const Rates<2> r = rates_of(P, prm);
  Vec<2> body = Vec<2>::Zero();
  double scale = 0.0;
  std::size_t felt = 0;
  for (std::size_t a = 0; a < P.size(); ++a) {
    const Vec<2> f = P.mass[a] * r.acc[a];
    if (P.kind[a] == ParticleKind::body) {
      body += f;
      felt += f.norm() > 0.0;
    }
    if (P.kind[a] == ParticleKind::wall) {
      EXPECT_EQ(r.acc[a], Vec<2>::Zero());
    }
    scale += f.norm();
  }
  EXPECT_GT(felt, 20u);
  EXPECT_GT(body.norm(), 1e-3 * scale);
  // the fixed walls take the rest: fluid + body + (what the walls would feel) = 0; compare with
  // the walls' share computed as if they were bodies too
  for (std::size_t a = 0; a < P.size(); ++a) {
    if (P.kind[a] == ParticleKind::wall) P.kind[a] = ParticleKind::body;
  }
  const Rates<2> all = rates_of(P, prm);
  Vec<2> total = Vec<2>::Zero();
  Vec<2> body_again = Vec<2>::Zero();
  for (std::size_t a = 0; a < P.size(); ++a) {
    total += P.mass[a] * all.acc[a];
    if (P.kind[a] == ParticleKind::body && P.pos[a][0] > 10.5 * kDp) body_again += P.mass[a] * all.acc[a];
  }
  std::printf("body reaction: |F_body| = %.4g N/m, |sum of m a| = %.2e of sum |m a| = %.4g\n",
              body.norm(), total.norm(), scale);
  EXPECT_LT(total.norm(), 1e-13 * scale);  // every pair's two terms cancel
  EXPECT_LT((body_again - body).norm(), 1e-13 * scale);  // a body's force does not depend on others
}

TEST(Interaction, WallParticlesFollowContinuityAndDoNotAccelerate) {
  Particles<2> P = wall_case(10);
  auto prm = params<2>(0.2, true);
  update_pressure(P, prm.eos);
  const WendlandKernel<2> W{kH};
  const Rates<2> r = rates_of(P, prm);
  int walls_with_fluid = 0;
  for (std::size_t a = 0; a < P.size(); ++a) {
    if (P.kind[a] != ParticleKind::wall) continue;
    EXPECT_EQ(r.acc[a], Vec<2>::Zero()) << a;
    // Continuity over the fluid neighbours only (wall-wall pairs do not interact).
    double drho = 0.0, scale = 0.0;
    for (std::size_t b = 0; b < P.size(); ++b) {
      const Vec<2> rab = P.pos[a] - P.pos[b];
      if (b == a || P.kind[b] != ParticleKind::fluid || !(rab.squaredNorm() < 4 * kH * kH))
        continue;
      const double t = P.mass[b] * (P.vel[a] - P.vel[b]).dot(W.grad(rab, rab.norm()));
      drho += t;
      scale += std::abs(t);
    }
    if (scale > 0.0) ++walls_with_fluid;
    EXPECT_NEAR(r.drho[a], drho, 1e-13 * scale + 1e-300) << a;
  }
  EXPECT_GT(walls_with_fluid, 3 * 24);  // rows 2-4 of 24 at least
  // A wall particle in the bottom row, 5 dp - 0.25 dp > 2h below the fluid, sees only walls: no
  // rate although its neighbours at x >= 7 dp move differently.
  EXPECT_EQ(r.drho[idx(6, 0, 20)], 0.0);
}

// A fluid-buffer pair is a fluid-fluid pair for the fluid particle (interaction.hpp): with
// visco_bound_factor 0 and delta-SPH off for particles near a boundary, the fluid's rates next to
// buffer particles are those it has when the same particles are fluid, to round-off; the buffer
// particles themselves do not accelerate. Next to walls the rule does not apply (the check that
// the case discriminates).
TEST(Interaction, FluidBufferPairsAreFluidFluidPairs) {
  Particles<2> fluid = wall_case(23);
  Particles<2> P = fluid;
  mark_buffers(P);
  auto prm = params<2>(0.2, true);
  prm.visco_bound_factor = 0.0;
  prm.delta_sph.form = DeltaSph::Form::fourtakas;
  update_pressure(P, prm.eos);
  update_pressure(fluid, prm.eos);
  const Rates<2> r = rates_of(P, prm), f = rates_of(fluid, prm);
  double acc_err = 0.0, drho_err = 0.0, acc_scale = 0.0, drho_scale = 0.0;
  std::size_t next_to_buffer = 0, buffers = 0;
  for (std::size_t a = 0; a < P.size(); ++a) {
    if (is_buffer(P.kind[a])) {
      EXPECT_EQ(r.acc[a], Vec<2>::Zero()) << a;
      ++buffers;
    }
    if (P.kind[a] != ParticleKind::fluid) continue;
    const double x = P.pos[a][0];
    next_to_buffer += (x < 4.5 * kDp + 2 * kH || x > 19.5 * kDp - 2 * kH) ? 1 : 0;
    acc_err = std::max(acc_err, (r.acc[a] - f.acc[a]).norm());
    drho_err = std::max(drho_err, std::abs(r.drho[a] - f.drho[a]));
    acc_scale = std::max(acc_scale, f.acc[a].norm());
    drho_scale = std::max(drho_scale, std::abs(f.drho[a]));
  }
  std::printf("fluid next to buffers: %zu particles (%zu buffer), max |d acc| %.2e of %.3g, "
              "max |d drho| %.2e of %.3g\n", next_to_buffer, buffers, acc_err, acc_scale,
              drho_err, drho_scale);
  EXPECT_GT(next_to_buffer, 100u);
  EXPECT_GT(buffers, 100u);
  EXPECT_LT(acc_err, 1e-12 * acc_scale);
  EXPECT_LT(drho_err, 1e-12 * drho_scale);
  // Walls are not fluid: turning the bed to fluid changes the rates of the fluid above it
  // (viscosity of approaching pairs, and delta-SPH switched on).
  Particles<2> no_walls = fluid;
  for (auto& k : no_walls.kind) k = ParticleKind::fluid;
  update_pressure(no_walls, prm.eos);
  const Rates<2> nw = rates_of(no_walls, prm);
  double acc_wall = 0.0, drho_wall = 0.0;
  for (std::size_t a = 0; a < P.size(); ++a) {
    if (fluid.kind[a] != ParticleKind::fluid) continue;
    acc_wall = std::max(acc_wall, (nw.acc[a] - f.acc[a]).norm());
    drho_wall = std::max(drho_wall, std::abs(nw.drho[a] - f.drho[a]));
  }
  EXPECT_GT(acc_wall, 1e-3 * acc_scale);
  EXPECT_GT(drho_wall, 1e-2 * drho_scale);
}

// compute_rates against the oracle (to summation order) in every variant: ViscoBoundFactor,
// delta-SPH form and on/off, and the three evaluations of the Fourtakas term (series K = 8, 16,
// std::pow), with walls, a moving wall strip, buffer particles and body particles.
template <int D>
void expect_matches_oracle(const Particles<D>& P0, InteractionParams<D> prm, const char* what) {
  Particles<D> P = P0;
  update_pressure(P, prm.eos);
  int variant = 0;
  for (double vbf : {1.0, 0.0, 0.5})
    for (auto form : {DeltaSph::Form::molteni_colagrossi, DeltaSph::Form::fourtakas})
      for (double delta : {0.1, 0.0}) {
        prm.visco_bound_factor = vbf;
        prm.delta_sph.form = form;
        prm.delta_sph.delta = delta;
        const Rates<D> r = rates_of(P, prm);
        const Rates<D> o = brute_force(P, prm);
        double acc_err = 0.0, drho_err = 0.0, acc_scale = 0.0, drho_scale = 0.0;
        for (std::size_t a = 0; a < P.size(); ++a) {
          acc_err = std::max(acc_err, (r.acc[a] - o.acc[a]).norm());
          drho_err = std::max(drho_err, std::abs(r.drho[a] - o.drho[a]));
          acc_scale = std::max(acc_scale, o.acc[a].norm());
          drho_scale = std::max(drho_scale, std::abs(o.drho[a]));
        }
        EXPECT_LT(acc_err, 1e-12 * acc_scale) << what << " variant " << variant;  // summation order
        EXPECT_LT(drho_err, 1e-12 * drho_scale) << what << " variant " << variant;
        EXPECT_DOUBLE_EQ(r.max_visc, o.max_visc) << what;
        EXPECT_GT(r.max_visc, 0.0);
        ++variant;
      }
}

TEST(Interaction, MatchesBruteForceOracle) {
  Particles<2> P = wall_case(11);
  mark_buffers(P);
  for (std::size_t a = 0; a < P.size(); ++a) {  // part of the bed is a (moving) body
    if (P.kind[a] == ParticleKind::wall && P.pos[a][0] > 14.5 * kDp) P.kind[a] = ParticleKind::body;
  }
  for (double c0 : {0.0, 10.0, 5.0}) {  // Fourtakas series K = 8, K = 16, std::pow fallback
    auto prm = params<2>(0.2, true);
    if (c0 > 0.0) prm.eos.c0 = c0;
    const HydrostaticSeries hs(prm.eos, kG * 2.0 * prm.h);
    std::printf("oracle, 2-D, c0 = %.1f m/s: Fourtakas series order %d\n", prm.eos.c0,
                hs.order());
    expect_matches_oracle(P, prm, "2-D");
  }
  // The near-boundary rule of eq. (9) matters: a fluid particle next to the wall has no
  // delta-SPH term, one in the interior has.
  auto prm = params<2>(0.2, true);
  update_pressure(P, prm.eos);
  const Rates<2> with = rates_of(P, prm);
  prm.delta_sph.delta = 0.0;
  const Rates<2> without = rates_of(P, prm);
  EXPECT_EQ(with.drho[idx(10, 5, 20)], without.drho[idx(10, 5, 20)]);  // one row above the bed
  EXPECT_NE(with.drho[idx(10, 12, 20)], without.drho[idx(10, 12, 20)]);
}

TEST(Interaction, MatchesBruteForceOracleIn3D) {
  Particles<3> P = lattice3(8);
  perturb(P, 0.25, 13);
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> uv(-0.2, 0.2), ur(0.0, 8.0);
  for (std::size_t a = 0; a < P.size(); ++a) {
    P.rho[a] = kRho0 + ur(rng);
    if (P.pos[a][2] < 1.5 * kDp || P.pos[a][0] < 0.5 * kDp) {
      P.kind[a] = ParticleKind::wall;
    } else {
      P.vel[a] = Vec<3>(uv(rng), uv(rng), uv(rng));
    }
  }
  expect_matches_oracle(P, params<3>(0.2, true), "3-D");
  const Rates<3> r = rates_of(P, params<3>(0.2, true));
  for (std::size_t a = 0; a < P.size(); ++a) {
    if (P.kind[a] == ParticleKind::wall) {
      EXPECT_EQ(r.acc[a], Vec<3>::Zero());
    }
  }
}

TEST(Interaction, WorkspaceIsReusedWithoutAllocating) {
  Particles<2> P = wall_case(18);
  auto prm = params<2>(0.2, true);
  update_pressure(P, prm.eos);
  const CellList<2> cells = cells_for(P, prm.h);
  InteractionWorkspace<2> ws;
  Rates<2> r1, r2;
  compute_rates(P, cells, prm, r1, ws);
  const void* data = ws.acc.data();
  const std::size_t bytes = ws.memory_bytes();
  EXPECT_GT(bytes, P.size() * (2 * sizeof(Vec<2>) + 6 * sizeof(double)));
  compute_rates(P, cells, prm, r2, ws);
  EXPECT_EQ(ws.acc.data(), data);
  EXPECT_EQ(ws.memory_bytes(), bytes);
  for (std::size_t a = 0; a < P.size(); ++a) {
    EXPECT_EQ(r1.acc[a], r2.acc[a]);
    EXPECT_EQ(r1.drho[a], r2.drho[a]);
  }
}

// compute_rates adds each particle's pair terms in an order fixed by the cell grid (blocks of
// cells, colour by colour), not by the threads: bit-identical for any thread count.
TEST(Interaction, BitIdenticalWithOneTwoAndThreeThreads) {
  Particles<2> P = wall_case(12);
  auto prm = params<2>(0.2, true);
  prm.delta_sph.form = DeltaSph::Form::fourtakas;
  update_pressure(P, prm.eos);
  const int saved = thread_team().size();
  const std::size_t saved_min = min_parallel_particles().exchange(0);  // a small case, threaded
  set_thread_count(1);
  const Rates<2> one = rates_of(P, prm);
  for (int threads : {2, 3}) {
    set_thread_count(threads);
    ASSERT_EQ(thread_team().size(), threads);
    thread_team().governor().set_adaptive(false);  // the team itself, whatever it costs
    const Rates<2> many = rates_of(P, prm);
    for (std::size_t a = 0; a < P.size(); ++a) {
      EXPECT_EQ(one.acc[a], many.acc[a]) << a;
      EXPECT_EQ(one.drho[a], many.drho[a]) << a;
    }
    EXPECT_EQ(one.max_visc, many.max_visc);
  }
  set_thread_count(saved);
  min_parallel_particles() = saved_min;
}

}  // namespace
}  // namespace wavebroker::sph
