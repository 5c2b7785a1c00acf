// Particle shifting (sph_client/sph/particle_shifting.hpp): no shift inside an even lattice, the
// formula against a sum written out by hand, the pair loop's sums against the gathered ones, the
// free-surface rule, only moving fluid particles shifted, close pairs pulled apart over repeated
// steps, the solver applying it, and the parameter checks.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "sph_client/sph/cell_list.hpp"
#include "sph_client/sph/interaction.hpp"
#include "sph_client/sph/particle_shifting.hpp"
#include "sph_client/sph/wendland_kernel.hpp"

namespace wavebroker::sph {
namespace {

constexpr double kDp = 0.01, kH = 2.0 * kDp, kRho = 1000.0;
const double kMass = kRho * kDp * kDp;

// A block of nx x nz fluid particles on the dp lattice, all moving with velocity v; its top row
// is a free surface.
Particles<2> block(int nx, int nz, const Vec<2>& v) {
  Particles<2> P;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < nz; ++j) {
      P.add(Vec<2>((i + 0.5) * kDp, (j + 0.5) * kDp), v, kRho, kMass, ParticleKind::fluid);
    }
  }
  return P;
}

CellList<2> cells_of(const Particles<2>& P) {
  CellList<2> c(2.0 * kH, Vec<2>(-0.1, -0.1), Vec<2>(0.5, 0.5));
  c.build(P.pos);
  return c;
}

// shifting_displacements with the reference (gathered) sums.
ShiftingStats displacements(const Particles<2>& P, double dt, const ShiftingParams& prm,
                            std::vector<Vec<2>>& shift) {
  const CellList<2> cells = cells_of(P);
  std::vector<Vec<2>> grad_c;
  std::vector<double> div_r;
  concentration_gradients(P, cells, kH, grad_c, div_r);
  return shifting_displacements(P, grad_c, div_r, kH, dt, prm, shift);
}

std::size_t nearest(const Particles<2>& P, const Vec<2>& x) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < P.size(); ++i) {
    if ((P.pos[i] - x).squaredNorm() < (P.pos[best] - x).squaredNorm()) best = i;
  }
  return best;
}

TEST(ParticleShifting, EvenLatticeInteriorIsNotShifted) {
  const Particles<2> P = block(20, 20, Vec<2>(0.3, 0.0));
  std::vector<Vec<2>> shift;
  displacements(P, 1e-4, ShiftingParams{2.0}, shift);
  const std::size_t c = nearest(P, Vec<2>(10.5 * kDp, 10.5 * kDp));  // 10 dp from every edge
  // The lattice's grad C vanishes by symmetry: round-off only (|grad C| ~ 1/h = 50 1/m).
  EXPECT_LT(shift[c].norm(), 1e-18);
}

TEST(ParticleShifting, DisplacementIsTheWrittenOutSum) {
  Particles<2> P = block(20, 20, Vec<2>(0.3, -0.4));
  const std::size_t a = nearest(P, Vec<2>(10.5 * kDp, 10.5 * kDp));
  P.pos[a] += Vec<2>(0.3 * kDp, 0.1 * kDp);  // towards its right-hand neighbour
  P.rho[a] = 1003.0;
  const double dt = 1e-4, A = 2.0;
  std::vector<Vec<2>> shift;
  const ShiftingStats s = displacements(P, dt, ShiftingParams{A}, shift);

  const WendlandKernel<2> W{kH};
  Vec<2> grad_c = Vec<2>::Zero();
  for (std::size_t b = 0; b < P.size(); ++b) {
    const Vec<2> rab = P.pos[a] - P.pos[b];
    const double r = rab.norm();
    if (b == a || r >= 2.0 * kH) continue;
    grad_c += (P.mass[b] / P.rho[b]) * W.grad(rab, r);
  }
  const Vec<2> expected = -A * kH * 0.5 * dt * grad_c;  // |v| = 0.5 m/s
  EXPECT_NEAR((shift[a] - expected).norm(), 0.0, 1e-12 * expected.norm());
  EXPECT_LT(shift[a][0], 0.0) << "not moved back towards the gap it left behind";
  EXPECT_GT(shift[a][0], -0.3 * kDp);
  EXPECT_EQ(s.shifted + s.free_surface, P.size());
  EXPECT_GT(s.free_surface, 0u);
}

TEST(ParticleShifting, PairLoopSumsEqualTheGatheredOnes) {
  // A disturbed block with a wall row under it: compute_rates' symmetric sums (each pair once,
  // added to both) against the per-particle gather.
  Particles<2> P = block(16, 12, Vec<2>(0.2, 0.1));
  for (int i = -4; i < 20; ++i) {
    P.add(Vec<2>((i + 0.5) * kDp, -0.5 * kDp), Vec<2>::Zero(), 1001.0, kMass, ParticleKind::wall);
  }
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != ParticleKind::fluid) continue;
    P.pos[i] += 0.2 * kDp * Vec<2>(std::sin(7.0 * i), std::cos(11.0 * i));
    P.rho[i] = 1000.0 + 2.0 * std::sin(3.0 * i);
  }
  InteractionParams<2> prm;
  prm.eos.c0 = 20.0;
  prm.h = kH;
  prm.gravity = Vec<2>(0.0, -9.81);
  prm.concentration = true;
  update_pressure(P, prm.eos);
  const CellList<2> cells = cells_of(P);
  Rates<2> r;
  compute_rates(P, cells, prm, r);
  std::vector<Vec<2>> grad_c;
  std::vector<double> div_r;
  concentration_gradients(P, cells, kH, grad_c, div_r);
  ASSERT_EQ(r.grad_c.size(), P.size());
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != ParticleKind::fluid) continue;  // walls: the pair loop skips wall pairs
    EXPECT_NEAR((r.grad_c[i] - grad_c[i]).norm(), 0.0, 1e-12 * 50.0) << i;  // |grad C| ~ 1/h
    EXPECT_NEAR(r.div_r[i], div_r[i], 1e-12) << i;
  }
  prm.concentration = false;
  compute_rates(P, cells, prm, r);
  EXPECT_TRUE(r.grad_c.empty());
}

TEST(ParticleShifting, FreeSurfaceRowsAndOtherKindsStay) {
  // The top row of a lattice has div r = 1.18, the second 1.63, the third 1.94 (2 inside, h = 2
  // dp in 2-D; computed from the Wendland kernel on the lattice): the threshold 1.95 leaves the
  // top three rows alone.
  Particles<2> P = block(20, 20, Vec<2>(0.3, 0.0));
  P.add(Vec<2>(0.1, -0.5 * kDp), Vec<2>(0.3, 0.0), kRho, kMass, ParticleKind::wall);
  const std::size_t top = nearest(P, Vec<2>(0.1, 19.5 * kDp));
  const std::size_t second = nearest(P, Vec<2>(0.1, 18.5 * kDp));
  const std::size_t third = nearest(P, Vec<2>(0.1, 17.5 * kDp));
  const std::size_t fourth = nearest(P, Vec<2>(0.1, 16.5 * kDp));
  std::vector<Vec<2>> shift;
  const ShiftingStats s = displacements(P, 1e-4, ShiftingParams{2.0}, shift);
  EXPECT_EQ(shift[top], Vec<2>::Zero());
  EXPECT_EQ(shift[second], Vec<2>::Zero());
  EXPECT_EQ(shift[third], Vec<2>::Zero());
  EXPECT_NE(shift[fourth], Vec<2>::Zero());  // full support below: shifted
  EXPECT_EQ(shift.back(), Vec<2>::Zero());   // the wall particle
  // 20 columns, 3 rows near the surface, plus the bottom rows and side columns of the block,
  // whose support is cut as well: far more than the top row's 20.
  EXPECT_GE(s.free_surface, 60u);
}

TEST(ParticleShifting, ParticlesAtRestAreNotShifted) {
  Particles<2> P = block(12, 12, Vec<2>::Zero());
  P.pos[nearest(P, Vec<2>(0.06, 0.06))] += Vec<2>(0.4 * kDp, 0.0);
  std::vector<Vec<2>> shift;
  displacements(P, 1e-4, ShiftingParams{2.0}, shift);
  for (const Vec<2>& d : shift) EXPECT_EQ(d, Vec<2>::Zero());
}

TEST(ParticleShifting, RepeatedStepsPullAClosePairApart) {
  Particles<2> P = block(20, 20, Vec<2>(0.3, 0.0));
  const std::size_t a = nearest(P, Vec<2>(10.5 * kDp, 10.5 * kDp));
  const std::size_t b = nearest(P, Vec<2>(11.5 * kDp, 10.5 * kDp));
  P.pos[a] += Vec<2>(0.45 * kDp, 0.0);  // 0.55 dp from b
  const double d0 = (P.pos[a] - P.pos[b]).norm();
  // The Wendland kernel's pair force vanishes as r -> 0, so without shifting nothing but the
  // pressure, whatever the spacing, acts on such a pair. 2000 steps of 1e-4 s at 0.3 m/s move a
  // particle 0.06 m = 6 dp in all; each shift is -A h |v| dt grad C.
  for (int n = 0; n < 2000; ++n) {
    std::vector<Vec<2>> grad_c;
    std::vector<double> div_r;
    concentration_gradients(P, cells_of(P), kH, grad_c, div_r);
    apply_shifting(P, grad_c, div_r, kH, 1e-4, ShiftingParams{2.0});
  }
  const double d1 = (P.pos[a] - P.pos[b]).norm();
  EXPECT_LT(d0, 0.56 * kDp);
  EXPECT_GT(d1, 0.85 * kDp) << "from " << d0 / kDp << " dp to " << d1 / kDp << " dp";
}

TEST(ParticleShifting, RefusesBadParameters) {
  EXPECT_THROW(validate(ShiftingParams{-1.0}), InputError);
  EXPECT_THROW(validate(ShiftingParams{std::nan("")}), InputError);
  EXPECT_NO_THROW(validate(ShiftingParams{0.0}));
  EXPECT_EQ(ShiftingParams::threshold<2>(), 1.95);
  EXPECT_EQ(ShiftingParams::threshold<3>(), 2.75);
  EXPECT_FALSE(ShiftingParams{}.enabled());
}

}  // namespace
}  // namespace wavebroker::sph
