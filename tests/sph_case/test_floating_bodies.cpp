// Floating bodies in SPH end to end (case file "bodies" -> sph_client/case/floating_bodies.hpp ->
// sph/rigid_body.hpp through the solver) at dp = 0.02 m: a fixed submerged box gets the
// hydrostatic force rho g V (within 2 %), the pitch convention, the case errors. The runs of
// several seconds (the Archimedes draft, the heave decay) are test_floating_bodies_long.cpp.
// All with the default physics (case_physics.hpp): the wall correction (mDBC, paper section 3.2)
// on the body, plain DBC on the tank. Tolerances marked "measured" are what these tests printed,
// with the margin next to them.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "sph_client/case/case_file.hpp"
#include "sph_client/case/case_run.hpp"
#include "support/csv_table.hpp"
#include "sph_case/floating_case.hpp"

namespace wavebroker::sph {
namespace {

using namespace floating_case;

// Box 0.2 m x 0.1 m held fixed 0.14 m under the surface of 0.4 m of water: the fluid's force is
// the buoyancy rho0 g V = 196.2 N/m up, no horizontal force, no moment.
TEST(FloatingBodies, FixedSubmergedBoxGetsTheHydrostaticForce) {
  const auto j = tank_case(1.0, 0.4, 1.0,
                           R"({"name": "block", "shape": "box", "lower": [0.4, 0.16],
                               "upper": [0.6, 0.26], "relative_density": 2.0,
                               "fixed": ["x", "z", "theta"]})");
  const std::string dir = testing::TempDir() + "fixed_body_run";
  const RunSummary s = run_case(read_case(j), dir);
  ASSERT_GE(s.t_end, 1.0);
  const Table body = read_csv(dir + "/body.csv");
  const auto t = body.col("t");
  const double fz = mean_after(t, body.col("fz"), 0.5);
  const double fx = mean_after(t, body.col("fx"), 0.5);
  const double my = mean_after(t, body.col("my"), 0.5);
  const double buoyancy = kRho0 * kG * 0.2 * 0.1;
  std::printf("fixed body: fz = %.3f N/m (rho g V = %.3f, error %+.3f %%), fx = %.2e, my = %.2e\n",
              fz, buoyancy, 100.0 * (fz / buoyancy - 1.0), fx, my);
  // Measured: +0.013 % (196.23 N/m) over 0.5-1 s.
  EXPECT_NEAR(fz, buoyancy, 0.02 * buoyancy);
  EXPECT_NEAR(fx, 0.0, 0.005 * buoyancy);
  EXPECT_NEAR(my, 0.0, 0.005 * buoyancy * 0.1);
  EXPECT_DOUBLE_EQ(body.col("z").back(), body.col("z").front());
}

// body.csv's pitch is about +y (from +z towards +x, the data's convention): a body spun at
// +0.5 rad/s moves its top towards +x, and the row reports +28.6 deg/s.
TEST(FloatingBodies, PitchIsAboutPlusYAsInTheData) {
  const CaseSpec c = read_case(tank_case(1.0, 0.3, 1.0, R"({"shape": "box", "lower": [0.4, 0.26],
      "upper": [0.6, 0.36], "relative_density": 0.5, "omega": 0.5})"));
  Geometry2 g = fill_geometry(c.geometry);
  const RigidBodies<2> b = make_bodies(c.bodies, c.geometry.bodies, g, c.geometry.dp, 1000.0);
  const auto row = body_row(b, 0, 0.0);
  EXPECT_NEAR(row[6], 0.5 * 180.0 / kPi, 1e-9);  // omega_deg_s
  const auto& P = g.particles;
  for (std::size_t i : g.body_members[0]) {
    const Vec<2> r = P.pos[i] - b.state(0).centre;
    EXPECT_NEAR(P.vel[i][0], 0.5 * r[1], 1e-12);   // top (r_z > 0) towards +x
    EXPECT_NEAR(P.vel[i][1], -0.5 * r[0], 1e-12);  // right side (r_x > 0) down
  }
}

TEST(FloatingBodies, CaseErrorsNameTheBody) {
  const std::string good = R"({"name": "box", "shape": "box", "lower": [0.4, 0.26],
                                "upper": [0.6, 0.36], "relative_density": 0.5})";
  EXPECT_NO_THROW(read_case(tank_case(1.0, 0.3, 1.0, good)));
  const auto message = [](const nlohmann::json& j) {
    try {
      const CaseSpec c = read_case(j);
      Geometry2 g = fill_geometry(c.geometry);
      make_bodies(c.bodies, c.geometry.bodies, g, c.geometry.dp, 1000.0);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(tank_case(1.0, 0.3, 1.0, R"({"shape": "box", "lower": [0.4, 0.26],
      "upper": [0.6, 0.36]})")).find("case.bodies[0].mass: give exactly one"), std::string::npos);
  EXPECT_NE(message(tank_case(1.0, 0.3, 1.0, R"({"shape": "line", "points": [[0, 0], [1, 1]],
      "mass": 1})")).find("case.bodies[0]"), std::string::npos);
  EXPECT_NE(message(tank_case(1.0, 0.3, 1.0, R"({"shape": "box", "lower": [0.4, 0.26],
      "upper": [0.6, 0.36], "mass": 1, "fixed": ["y"]})")).find("fixed: unknown degree"),
            std::string::npos);
  EXPECT_NE(message(tank_case(1.0, 0.3, 1.0, R"({"shape": "box", "lower": [0.4, 0.26],
      "upper": [0.6, 0.36], "mass": 1, "colour": "red"})")).find("colour"), std::string::npos);
  {  // faces off the lattice: a warning naming the area
    const CaseSpec c = read_case(tank_case(1.0, 0.3, 1.0, R"({"shape": "box", "lower": [0.415, 0.26],
        "upper": [0.6, 0.36], "relative_density": 0.5})"));
    Geometry2 g = fill_geometry(c.geometry);
    std::vector<std::string> warnings;
    const RigidBodies<2> b = make_bodies(c.bodies, c.geometry.bodies, g, c.geometry.dp, 1000.0, &warnings);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("off the dp lattice"), std::string::npos) << warnings[0];
    EXPECT_NEAR(b.spec(0).mass, 0.5 * 1000.0 * 9 * 5 * kDp * kDp, 1e-9);
  }
  // overlapping the tank's bottom
  EXPECT_NE(message(tank_case(1.0, 0.3, 1.0, R"({"shape": "box", "lower": [0.4, -0.04],
      "upper": [0.6, 0.1], "mass": 1})")).find("overlaps a wall"), std::string::npos);
  EXPECT_NE(message(tank_case(1.0, 0.3, 1.0, R"({"shape": "box", "lower": [0.4, 0.26],
      "upper": [0.6, 0.36], "mass": 1, "inertia": -2})")).find("inertia"), std::string::npos);
}

}  // namespace
}  // namespace wavebroker::sph
