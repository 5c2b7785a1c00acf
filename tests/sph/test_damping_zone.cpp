// Passive damping zone (sph_client/sph/damping_zone.hpp): the quadratic weight, the reduction of
// one step, only fluid touched, a zone facing -x, and the velocity's exponential decay over many
// steps (v(t) = v0 exp(-beta f^2 t) as dt -> 0).

#include <cmath>

#include <gtest/gtest.h>

#include "sph_client/sph/damping_zone.hpp"

namespace wavebroker::sph {
namespace {

TEST(DampingZone, QuadraticWeightAndOneStepsReduction) {
  const DampingZone z{5.0, 8.0, 10.0};
  EXPECT_EQ(z.weight(4.0), 0.0);
  EXPECT_EQ(z.weight(5.0), 0.0);
  EXPECT_DOUBLE_EQ(z.weight(6.5), 0.25);
  EXPECT_EQ(z.weight(8.0), 1.0);
  EXPECT_EQ(z.weight(9.0), 1.0);  // full beyond the end
  const DampingZone back{-1.0, -3.0, 10.0};  // faces -x
  EXPECT_DOUBLE_EQ(back.weight(-2.0), 0.25);
  EXPECT_EQ(back.weight(0.0), 0.0);

  Particles<2> P;
  P.add(Vec<2>(4.0, 0.1), Vec<2>(1.0, 2.0), 1000.0, 1.0, ParticleKind::fluid);
  P.add(Vec<2>(6.5, 0.1), Vec<2>(1.0, 2.0), 1000.0, 1.0, ParticleKind::fluid);
  P.add(Vec<2>(6.5, 0.0), Vec<2>(1.0, 2.0), 1000.0, 1.0, ParticleKind::wall);
  P.add(Vec<2>(9.0, 0.1), Vec<2>(1.0, 2.0), 1000.0, 1.0, ParticleKind::fluid);
  z.apply(P, 1e-3);
  EXPECT_EQ(P.vel[0], Vec<2>(1.0, 2.0));
  EXPECT_NEAR(P.vel[1][0], 1.0 - 1e-3 * 10.0 * 0.25, 1e-15);
  EXPECT_NEAR(P.vel[1][1], 2.0 * (1.0 - 1e-3 * 10.0 * 0.25), 1e-15);
  EXPECT_EQ(P.vel[2], Vec<2>(1.0, 2.0));  // walls are not damped
  EXPECT_NEAR(P.vel[3][0], 1.0 - 1e-2, 1e-15);
  z.apply(P, 1.0);  // dt beta f^2 > 1: the factor floors at 0, no reversal
  EXPECT_EQ(P.vel[3], Vec<2>(0.0, 0.0));
}

TEST(DampingZone, ManyStepsDecayExponentially) {
  const DampingZone z{0.0, 1.0, 10.0};
  Particles<2> P;
  P.add(Vec<2>(0.5, 0.0), Vec<2>(1.0, 0.0), 1000.0, 1.0, ParticleKind::fluid);
  const double dt = 1e-4;
  for (int n = 0; n < 10000; ++n) z.apply(P, dt);  // 1 s; (1 - a dt)^n is exp(-a t) to 2.6e-5
  EXPECT_NEAR(P.vel[0][0], std::exp(-10.0 * 0.25 * 1.0), 1e-4);
}

}  // namespace
}  // namespace wavebroker::sph
