// Floating bodies in SPH end to end, the runs of several seconds (label "long"): a box of half
// the water's density settles at its Archimedes draft (within dp/4) and stays level; a box
// released in heave oscillates with a natural period whose added mass lies between none and the
// high-frequency limit of a rectangle. All at dp = 0.02 m with the default physics: the wall
// correction (mDBC, paper section 3.2) on the body, plain DBC on the tank. Tolerances marked
// "measured" are what these tests printed, with the margin next to them.

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "sph_case/floating_case.hpp"
#include "sph_client/case/case_file.hpp"
#include "sph_client/case/case_run.hpp"

namespace wavebroker::sph {
namespace {

using namespace floating_case;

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
// below it). A loose check by design; it prints the measured period and added mass.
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

}  // namespace
}  // namespace wavebroker::sph
