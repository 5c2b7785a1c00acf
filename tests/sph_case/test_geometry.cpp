// Case geometry (sph_client/case/geometry.hpp): shapes on the dp lattice, the drop rules, ghost
// offsets and the hydrostatic initial density.

#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "sph_client/case/geometry.hpp"
#include "sph_client/sph/lattice_fill.hpp"

namespace wavebroker::sph {
namespace {

constexpr double kDp = 0.01, kG = 9.81;

GeometrySpec2 spec_with(std::vector<Shape2> fluid, std::vector<Shape2> walls) {
  GeometrySpec2 g;
  g.dp = kDp;
  g.fluid = std::move(fluid);
  g.walls = std::move(walls);
  g.g = kG;
  g.eos.c0 = 20.0;
  return g;
}

Shape2 box(Vec<2> lo, Vec<2> hi, Shape2::Kind k = Shape2::Kind::box) {
  Shape2 s;
  s.kind = k;
  s.lower = lo;
  s.upper = hi;
  s.where = "test";
  return s;
}

TEST(CaseGeometry, TankAndBoxGiveTheSameParticlesAsFillTank) {
  Shape2 tank = box({0, 0}, {0.4, 0.35}, Shape2::Kind::tank);
  tank.layers = 3;
  const Geometry2 g = fill_geometry(spec_with({box({0, 0}, {0.4, 0.3})}, {tank}));

  TankSpec<2> t;
  t.dp = kDp;
  t.lower = Vec<2>(0, 0);
  t.upper = Vec<2>(0.4, 0.35);
  t.water_level = 0.3;
  t.layers = 3;
  t.eos.c0 = 20.0;
  const TankFill<2> ref = fill_tank(t);
  ASSERT_EQ(g.fluid_count, ref.fluid_count);
  ASSERT_EQ(g.wall_count, ref.wall_count);
  EXPECT_EQ(g.fluid_dropped_near_walls, 0u);
  EXPECT_EQ(g.walls_dropped_as_duplicates, 0u);
  // Same particles in some order: match by position.
  const auto key = [](const Particles<2>& P, std::size_t i) {
    return std::make_tuple(static_cast<int>(P.kind[i]), std::lround(P.pos[i][0] / kDp * 2),
                           std::lround(P.pos[i][1] / kDp * 2));
  };
  std::vector<std::size_t> a(g.particles.size()), b(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = b[i] = i;
  std::sort(a.begin(), a.end(), [&](auto i, auto j) { return key(g.particles, i) < key(g.particles, j); });
  std::sort(b.begin(), b.end(), [&](auto i, auto j) { return key(ref.particles, i) < key(ref.particles, j); });
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto i = a[k], j = b[k];
    ASSERT_NEAR((g.particles.pos[i] - ref.particles.pos[j]).norm(), 0.0, 1e-12);
    EXPECT_NEAR(g.particles.rho[i], ref.particles.rho[j], 1e-9) << "particle at " << g.particles.pos[i].transpose();
    EXPECT_NEAR((g.particles.ghost[i] - ref.particles.ghost[j]).norm(), 0.0, 1e-12);
  }
}

TEST(CaseGeometry, PolygonFluidFillsItsArea) {
  Shape2 tri;
  tri.kind = Shape2::Kind::polygon;
  tri.points = {{0.0, 0.0}, {0.5, 0.0}, {0.0, 0.3}};
  tri.where = "test";
  const Geometry2 g = fill_geometry(spec_with({tri}, {}));
  const double area = 0.5 * 0.5 * 0.3, perimeter = 0.5 + 0.3 + std::hypot(0.5, 0.3);
  // Lattice points inside a shape: area/dp^2 up to O(perimeter/dp).
  EXPECT_NEAR(static_cast<double>(g.fluid_count) * kDp * kDp, area, 0.5 * perimeter * kDp);
  for (const auto& x : g.particles.pos) EXPECT_TRUE(inside_polygon(tri.points, x));
}

TEST(CaseGeometry, SlopedLineWallHasSpacedLayersMirrorGhostsAndDropsFluidBehindIt) {
  // A 1:2 beach from (0.2, 0) to (0.6, 0.2), layers below it (right of the direction of travel).
  Shape2 line;
  line.kind = Shape2::Kind::line;
  line.points = {{0.2, 0.0}, {0.6, 0.2}};
  line.layers = 2;
  line.where = "test";
  const Geometry2 g = fill_geometry(spec_with({box({0, 0}, {0.8, 0.15})}, {line}));
  const Vec<2> a(0.2, 0.0), t = Vec<2>(0.4, 0.2).normalized(), n(t[1], -t[0]);
  const double len = std::hypot(0.4, 0.2);
  EXPECT_EQ(g.wall_count, 2u * static_cast<std::size_t>(std::lround(len / kDp)));
  for (std::size_t i = g.fluid_count; i < g.particles.size(); ++i) {
    const Vec<2> r = g.particles.pos[i] - a;
    const double depth = r.dot(n);  // below the line: > 0
    EXPECT_TRUE(std::abs(depth - 0.5 * kDp) < 1e-9 || std::abs(depth - 1.5 * kDp) < 1e-9) << depth;
    // Ghost: the mirror image across the line.
    EXPECT_NEAR((g.particles.ghost[i] + 2.0 * depth * n).norm(), 0.0, 1e-9);
  }
  // No fluid particle within 0.75 dp of a wall particle, and none under the beach.
  EXPECT_GT(g.fluid_dropped_near_walls, 0u);
  for (std::size_t i = 0; i < g.fluid_count; ++i) {
    const Vec<2> r = g.particles.pos[i] - a;
    if (r.dot(t) > 0.0 && r.dot(t) < len) {
      EXPECT_LT(r.dot(n), 0.0) << g.particles.pos[i].transpose();
    }
    for (std::size_t j = g.fluid_count; j < g.particles.size(); ++j) {
      ASSERT_GE((g.particles.pos[i] - g.particles.pos[j]).norm(), 0.75 * kDp);
    }
  }
}

TEST(CaseGeometry, HydrostaticDensityFollowsEachColumnsTop) {
  // Two columns of different height: the density at the bottom follows each one's own top.
  const Geometry2 g = fill_geometry(spec_with({box({0, 0}, {0.1, 0.2}), box({0.1, 0}, {0.2, 0.1})}, {}));
  TaitEos eos;
  eos.c0 = 20.0;
  for (std::size_t i = 0; i < g.fluid_count; ++i) {
    const Vec<2>& x = g.particles.pos[i];
    const double top = x[0] < 0.1 ? 0.2 : 0.1;
    EXPECT_NEAR(g.particles.rho[i], hydrostatic_density(eos, kG, top - x[1]), 1e-9);
  }
}

TEST(CaseGeometry, OverlapsAndBadShapesAreReported) {
  // A solid block inside the fluid: the fluid inside it is dropped; overlapping blocks dedupe.
  const Geometry2 g = fill_geometry(spec_with({box({0, 0}, {0.2, 0.2})},
                                              {box({0.05, 0.05}, {0.15, 0.15}),
                                               box({0.05, 0.05}, {0.15, 0.15})}));
  EXPECT_EQ(g.wall_count, 100u);
  EXPECT_EQ(g.walls_dropped_as_duplicates, 100u);
  EXPECT_EQ(g.fluid_count, 400u - 100u);
  EXPECT_EQ(g.fluid_dropped_near_walls, 100u);

  auto bad = box({0, 0}, {-1, 1});
  bad.where = "geometry.fluid[0]";
  try {
    fill_geometry(spec_with({bad}, {}));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("geometry.fluid[0].upper: expected"), std::string::npos) << e.what();
  }
  Shape2 tank = box({0.005, 0}, {0.4, 0.3}, Shape2::Kind::tank);
  tank.where = "geometry.walls[0]";
  EXPECT_THROW(fill_geometry(spec_with({box({0, 0}, {0.1, 0.1})}, {tank})), InputError);
  Shape2 line;
  line.kind = Shape2::Kind::line;
  line.points = {{0, 0}, {0, 0}};
  line.where = "geometry.walls[0]";
  EXPECT_THROW(fill_geometry(spec_with({box({0, 0}, {0.1, 0.1})}, {line})), InputError);
  // Fluid entirely inside a wall: nothing left.
  EXPECT_THROW(fill_geometry(spec_with({box({0, 0}, {0.1, 0.1})}, {box({-1, -1}, {1, 1})})), InputError);
}

TEST(CaseGeometry, GhostsLandingOnOtherWallsAreDroppedAndHugeShapesRefused) {
  // A block standing on the tank floor: the block's bottom row would mirror into the floor.
  Shape2 tank = box({0, 0}, {0.4, 0.3}, Shape2::Kind::tank);
  tank.layers = 2;
  const Geometry2 g = fill_geometry(spec_with({box({0, 0}, {0.4, 0.2})}, {tank, box({0.1, 0}, {0.2, 0.1})}));
  EXPECT_GT(g.ghosts_inside_walls, 0u);
  for (std::size_t i = g.fluid_count; i < g.particles.size(); ++i) {
    const Vec<2> ghost = g.particles.pos[i] + g.particles.ghost[i];
    if (g.particles.ghost[i].squaredNorm() == 0.0) continue;
    for (std::size_t j = g.fluid_count; j < g.particles.size(); ++j) {
      ASSERT_GT((ghost - g.particles.pos[j]).norm(), 0.5 * kDp);
    }
  }
  // 1000 m x 1000 m at dp = 1 cm is 1e10 points: refused before filling, naming the shape.
  auto huge = box({0, 0}, {1000, 1000});
  huge.where = "geometry.fluid[0]";
  try {
    fill_geometry(spec_with({huge}, {}));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("geometry.fluid[0]: too large"), std::string::npos) << e.what();
  }
  auto inf = box({0, 0}, {1e308, 1});
  inf.upper[0] = std::numeric_limits<double>::infinity();
  inf.where = "geometry.fluid[0]";
  EXPECT_THROW(fill_geometry(spec_with({inf}, {})), InputError);
}

TEST(CaseGeometry, PolylineHelpers) {
  const std::vector<Vec<2>> sq = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_TRUE(inside_polygon(sq, Vec<2>(0.5, 0.5)));
  EXPECT_FALSE(inside_polygon(sq, Vec<2>(1.5, 0.5)));
  EXPECT_NEAR((nearest_on_polyline(sq, true, Vec<2>(0.5, -0.2)) - Vec<2>(0.5, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((nearest_on_polyline(sq, true, Vec<2>(-0.1, 0.5)) - Vec<2>(0.0, 0.5)).norm(), 0.0, 1e-15);
  // Open: the closing edge (0,1)-(0,0) does not exist.
  EXPECT_NEAR((nearest_on_polyline(sq, false, Vec<2>(-0.1, 0.3)) - Vec<2>(0.0, 0.0)).norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace wavebroker::sph
