// Floating bodies in SPH end to end (case file "bodies" -> sph_client/case/floating_bodies.hpp ->
// sph/rigid_body.hpp through the solver): the issue's three checks at dp = 0.02 m (runs of 10-25 s
// here; docs/validation/floating_box.md has the dp = 0.01 m figures):
//   - a box of half the water's density settles at its Archimedes draft (within dp/4) and stays
//     level;
//   - a fixed submerged box gets the hydrostatic force rho g V (within 2 %);
//   - a box released in heave oscillates with a natural period whose added mass lies between
//     none and the high-frequency limit of a rectangle (see the test).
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

namespace wavebroker::sph {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81, kRho0 = 1000.0, kDp = 0.02;

using Table = testing_support::CsvTable;
const auto read_csv = testing_support::read_csv_table;

double mean_after(const std::vector<double>& t, const std::vector<double>& v, double t0) {
  double s = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= t0) {
      s += v[i];
      ++n;
    }
  }
  return n > 0 ? s / n : NAN;
}

// A tank `width` wide, its walls 0.3 m above the water of `depth`, and one body (its JSON spliced
// in).
nlohmann::json tank_case(double width, double depth, double t_end, const std::string& body) {
  char buf[2048];
  std::snprintf(buf, sizeof buf, R"({
    "name": "floating", "dp": %g,
    "time": {"t_end": %g},
    "geometry": {
      "fluid": [{"shape": "box", "lower": [0, 0], "upper": [%g, %g]}],
      "walls": [{"shape": "tank", "lower": [0, 0], "upper": [%g, %g], "layers": 4}]
    },
    "bodies": [%s],
    "output": {"gauges_every": 0.01, "diagnostics_every": 0.05, "progress_every": 0}
  })", kDp, t_end, width, depth, width, depth + 0.3, body.c_str());
  return nlohmann::json::parse(buf);
}

// Box 0.2 m x 0.1 m, relative density 0.5: Archimedes draft 0.05 m. Released 0.01 m above it
// (bottom at 0.26 m in 0.3 m of water) in a 1 m tank; the tank's sloshing keeps it bobbing by a
// few mm, so the draft is the mean over 1-3 s. The water level it floats in follows from the
// fluid's volume (sum m/rho, diagnostics.csv) plus the displaced area, over the tank's width:
// no elevation gauge, whose own error at this dp is a few mm.
TEST(FloatingBodies, HalfDensityBoxSettlesAtItsArchimedesDraftAndStaysLevel) {
  const auto j = tank_case(1.0, 0.3, 3.0,
                           R"({"name": "box", "shape": "box", "lower": [0.4, 0.26],
                               "upper": [0.6, 0.36], "relative_density": 0.5})");
  const std::string dir = testing::TempDir() + "archimedes_run";
  const RunSummary s = run_case(read_case(j), dir);
  ASSERT_GE(s.t_end, 3.0);
  EXPECT_TRUE(s.worst.ok());
  const Table body = read_csv(dir + "/body.csv");
  const Table diag = read_csv(dir + "/diagnostics.csv");
  const double draft_expected = 0.5 * 0.1;  // M / (rho0 B) = 0.5 rho0 B H / (rho0 B)
  const double volume = mean_after(diag.col("t"), diag.col("fluid_volume"), 1.0);
  const double level = (volume + 0.2 * draft_expected) / 1.0;
  const double z_centre = mean_after(body.col("t"), body.col("z"), 1.0);
  const double draft = level - (z_centre - 0.05);
  double theta_max = 0.0;
  for (double th : body.col("theta_deg")) theta_max = std::max(theta_max, std::abs(th));
  std::printf("Archimedes: level %.5f m, centre %.5f m, draft %.5f m (expected %.3f, error %+.2f "
              "mm = %+.3f dp), |theta| max %.3f deg\n",
              level, z_centre, draft, draft_expected, 1e3 * (draft - draft_expected),
              (draft - draft_expected) / kDp, theta_max);
  // Measured: -2.3 mm (-0.12 dp) at dp = 0.02 m, |theta| 0.57 deg.
  EXPECT_NEAR(draft, draft_expected, 0.25 * kDp);
  EXPECT_LT(theta_max, 1.0);
  const auto x = body.col("x");
  EXPECT_NEAR(x.back(), 0.5, 0.25 * kDp) << "no drift in a symmetric tank";
}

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

// The paper's box (0.3 m x 0.2 m, half density: draft 0.1 m) in 0.4 m of water, held in surge
// and pitch, released 0.02 m above its equilibrium in a 3 m tank (its radiated waves come back
// after about 3.5 s; the run stops at 1.6 s; in a 2 m tank the second trough came 0.06 s later
// and the decay was no longer clean). Undamped period without added mass
// T0 = 2 pi sqrt(M / (rho g B)) = 0.634 s. Upper estimate: the added mass at infinite frequency,
// half the double body's (a 0.3 m x 0.2 m rectangle moving across its 0.3 m side in unbounded
// fluid, C_A = 1.43 for half-widths a/b = 1.5 between the tabulated 1.51 at 1 and 1.36 at 2:
// A_inf = C_A rho pi a^2 / 2 = 50.5 kg/m), T_inf = 2 pi sqrt((M + A_inf) / (rho g B)) = 1.04 s.
// The natural period from the decay (damped period between the first two troughs, corrected by
// the logarithmic decrement) must lie between the two: added mass present, but not more than
// the high-frequency value (the heave added mass of a box of B/T ~ 3 near this frequency lies
// below it). A loose check by design; the number it prints is in docs/validation/floating_box.md.
TEST(FloatingBodies, ReleasedBoxHeavesWithAnAddedMassBetweenNoneAndTheHighFrequencyLimit) {
  const auto j = tank_case(3.0, 0.4, 1.6,
                           R"({"name": "box", "shape": "box", "lower": [1.35, 0.32],
                               "upper": [1.65, 0.52], "relative_density": 0.5,
                               "fixed": ["x", "theta"]})");
  const std::string dir = testing::TempDir() + "heave_decay_run";
  const RunSummary s = run_case(read_case(j), dir);
  ASSERT_GE(s.t_end, 1.6);
  EXPECT_TRUE(s.worst.ok());
  const Table body = read_csv(dir + "/body.csv");
  const auto t = body.col("t");
  const auto z = body.col("z");
  const double B = 0.3, M = 0.5 * kRho0 * B * 0.2, k = kRho0 * kG * B;
  // Extrema after the release: trough, crest, trough.
  std::vector<std::size_t> ext;
  for (std::size_t i = 1; i + 1 < z.size(); ++i) {
    const bool trough = z[i] < z[i - 1] && z[i] <= z[i + 1];
    const bool crest = z[i] > z[i - 1] && z[i] >= z[i + 1];
    if ((trough || crest) && (ext.empty() || t[i] - t[ext.back()] > 0.2)) ext.push_back(i);
  }
  ASSERT_GE(ext.size(), 3u);
  const double T_d = t[ext[2]] - t[ext[0]];
  const double z_eq = 0.5 * (0.5 * (z[ext[0]] + z[ext[2]]) + z[ext[1]]);
  const double delta = std::log((z_eq - z[ext[0]]) / (z_eq - z[ext[2]]));  // per period
  const double zeta = delta / std::sqrt(4.0 * kPi * kPi + delta * delta);
  const double T_n = T_d * std::sqrt(1.0 - zeta * zeta);
  const double A = k * std::pow(T_n / (2.0 * kPi), 2) - M;
  const double A_inf = 1.43 * kRho0 * kPi * std::pow(B / 2.0, 2) / 2.0;
  std::printf("heave decay: troughs at %.3f, %.3f s, crest %.3f s; T_d = %.3f s, zeta = %.3f, "
              "T_n = %.3f s (no added mass %.3f s); added mass %.1f kg/m = %.2f rho pi B^2/8 "
              "(A_inf %.1f kg/m)\n",
              t[ext[0]], t[ext[2]], t[ext[1]], T_d, zeta, T_n,
              2.0 * kPi * std::sqrt(M / k), A, A / (kRho0 * kPi * B * B / 8.0), A_inf);
  // Measured: T_n = 0.826 s, zeta = 0.236, A = 20.9 kg/m (0.59 rho pi B^2 / 8).
  EXPECT_GT(A, 0.0);
  EXPECT_LT(A, A_inf);
  EXPECT_GT(zeta, 0.05) << "a surface-piercing box radiates: strongly damped";
  EXPECT_LT(z[ext[2]] - z_eq, 0.0);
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
