// The stand-alone runner end to end (sph_client/case/case_run.hpp): a closed sloshing tank run
// for 10 s keeps its mass and loses energy only (the issue's "energy and mass bookkeeping in a
// closed tank over 10 s"), and a coarse dam break writes every output file.

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "sph_client/case/case_run.hpp"
#include "support/csv_table.hpp"

namespace wavebroker::sph {
namespace {

using testing_support::read_csv_table;

// Tank 0.6 m wide; water 0.2 m deep on average with its surface tilted by +-0.05 m (a polygon):
// it sloshes. dp = 0.025 m, h = 2 dp, Symplectic, alpha = 0.01, Fourtakas delta 0.1, c0 = 15, no
// shifting (shifting moves particles without doing work, so the energy check needs it off).
TEST(CaseRun, ClosedSloshingTankKeepsItsMassAndOnlyLosesEnergyOverTenSeconds) {
  const auto j = nlohmann::json::parse(R"({
    "name": "sloshing",
    "dp": 0.025,
    "physics": {"c0": 15, "viscosity_alpha": 0.01, "visco_bound_factor": 1, "shifting": 0},
    "time": {"t_end": 10.0},
    "geometry": {
      "fluid": [{"shape": "polygon", "points": [[0, 0], [0.6, 0], [0.6, 0.15], [0, 0.25]]}],
      "walls": [{"shape": "tank", "lower": [0, 0], "upper": [0.6, 0.45], "layers": 4}]
    },
    "output": {"diagnostics_every": 0.05, "gauges_every": 0.05, "progress_every": 0},
    "gauges": [{"name": "eta_left", "type": "elevation", "x": 0.05}]
  })");
  const std::string dir = testing::TempDir() + "sloshing_run";
  const RunSummary s = run_case(read_case(j), dir);
  EXPECT_GE(s.t_end, 10.0);
  EXPECT_TRUE(s.worst.ok()) << s.worst.left_domain << " out, " << s.worst.bad_density << " bad";
  EXPECT_EQ(s.mass_end, s.mass_start);  // no particle created or lost: bit-identical sum

  const auto table = read_csv_table(dir + "/diagnostics.csv");
  const auto& rows = table.rows;
  ASSERT_GT(rows.size(), 150u);
  const std::size_t E = table.index("total"), K = table.index("kinetic"),
                    M = table.index("fluid_mass");
  EXPECT_EQ(table.unit("total"), "J/m");
  EXPECT_EQ(table.unit("fluid_mass"), "kg/m");
  // The sloshing energy: the potential energy of the tilt above the flat state,
  // rho g int eta^2/2 dx = 1000 9.81 (0.05^2 0.6 / 3) / 2 = 2.45 J/m (of 120 J/m in all).
  // Measured: E never rose above E0 in any row; 1.97 J/m lost over 10 s (80 % of the sloshing
  // energy: alpha = 0.01 at 8 particles per depth is strongly dissipative); KE 2.04 J/m at its
  // peak, 0.077 J/m at 10 s. (At dp = 0.04 m: 2.58 J/m lost, KE 1.93 -> 0.006 J/m.)
  const double sloshing = 2.45;
  double max_rise = 0.0, max_k = 0.0;
  for (const auto& r : rows) {
    max_rise = std::max(max_rise, r[E] - rows.front()[E]);
    max_k = std::max(max_k, r[K]);
    EXPECT_EQ(r[M], rows.front()[M]);
  }
  const double lost = rows.front()[E] - rows.back()[E];
  std::printf("sloshing tank: E0 = %.4f J/m, lost over 10 s = %.4f J/m (%.1f %% of the sloshing "
              "energy), largest rise above E0 = %.2e J/m, peak KE = %.4f J/m, final KE = %.4f J/m\n",
              rows.front()[E], lost, 100 * lost / sloshing, max_rise, max_k, rows.back()[K]);
  // Energy only decays (the time integration may add round-off-sized amounts):
  EXPECT_LT(max_rise, 1e-3 * sloshing);
  EXPECT_GT(lost, 0.0);
  // ... and the sloshing decays: the kinetic energy at the end is below its peak.
  EXPECT_LT(rows.back()[K], max_k);
  std::filesystem::remove_all(dir);
}

TEST(CaseRun, CoarseDamBreakWritesEveryOutput) {
  auto j = nlohmann::json::parse(R"({
    "dp": 0.04,
    "smoothing": {"coefh": 1.0},
    "physics": {"coefsound": 20, "viscosity_alpha": 0.02, "delta_sph_form": "fourtakas"},
    "time": {"t_end": 0.2, "scheme": "verlet"},
    "geometry": {
      "fluid": [{"shape": "box", "lower": [0, 0], "upper": [0.48, 0.96]}],
      "walls": [{"shape": "tank", "lower": [0, 0], "upper": [1.92, 1.2], "layers": 3}]
    },
    "gauges": [{"name": "front", "type": "front", "z_max": 0.1},
               {"name": "p", "type": "pressure", "at": [0.1, 0.1]},
               {"name": "u", "type": "velocity", "at": [0.3, 0.1]},
               {"name": "eta", "type": "elevation", "x": 0.2}],
    "output": {"vtk_every": 0.1, "gauges_every": 0.01, "progress_every": 0}
  })");
  const std::string dir = testing::TempDir() + "dambreak_run";
  const RunSummary s = run_case(read_case(j), dir);
  EXPECT_TRUE(s.worst.ok());
  for (const char* f : {"gauges.csv", "diagnostics.csv", "run.h5", "particles.pvd",
                        "particles_00000.vtu", "particles_00002.vtu"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  }
  const auto table = read_csv_table(dir + "/gauges.csv");
  const auto& rows = table.rows;
  EXPECT_EQ(table.names, (std::vector<std::string>{"t", "front", "p", "u_u", "u_w", "eta"}));
  EXPECT_EQ(table.units, (std::vector<std::string>{"s", "m", "Pa", "m/s", "m/s", "m"}));
  ASSERT_GE(rows.size(), 20u);
  // The front only advances, and by t = 0.2 s it has moved: T = t sqrt(2 g / a) = 1.28, where
  // Koshizuka & Oka measured Z = x/a = 1.6 (a = 0.48 m here; coarse, so only the direction is
  // asserted here; the validation is docs/results/dambreak.md).
  for (std::size_t k = 1; k < rows.size(); ++k) EXPECT_GE(rows[k][1], rows[k - 1][1] - 1e-12);
  EXPECT_GT(rows.back()[1], 0.48 * 1.3);
  // The column's base pressure starts hydrostatic, rho g (0.96 - 0.1) within 5 %, and falls.
  EXPECT_NEAR(rows.front()[2], 1000 * 9.81 * 0.86, 0.05 * 1000 * 9.81 * 0.86);
  EXPECT_LT(rows.back()[2], rows.front()[2]);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wavebroker::sph

namespace wavebroker::sph {
namespace {

// A coupled case whose fluid does not reach the declared still-water level, or whose thresholds
// are off the lattice, is refused before any connection is made (no broker needed here).
TEST(CaseRun, CoupledCaseOffTheLatticeOrTheStillWaterLevelIsRefused) {
  const auto base = nlohmann::json::parse(R"({
    "dp": 0.02, "time": {"t_end": 1.0},
    "geometry": {"fluid": [{"shape": "box", "lower": [0, 0], "upper": [2, 0.4]}],
                 "walls": [{"shape": "line", "points": [[-0.4, 0], [2.4, 0]], "layers": 4}]},
    "coupling": {"depth": 0.4, "inlet_x": 0, "outlet_x": 2, "dt": 0.01}
  })");
  const auto error = [](nlohmann::json j) {
    try {
      run_case(read_case(j), testing::TempDir() + "coupled_refused");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  auto j = base;
  j["coupling"]["depth"] = 0.44;
  EXPECT_NE(error(j).find("case.coupling.depth: the fluid is filled up to z = 0.4"), std::string::npos) << error(j);
  j = base;
  j["coupling"]["outlet_x"] = 1.99;
  EXPECT_NE(error(j).find("case.coupling.outlet_x: must lie on a lattice face"), std::string::npos) << error(j);
  j = base;
  j["coupling"]["gauges_x"] = {2.1};
  EXPECT_THROW(read_case(j), InputError);
  // Active absorption: on by default, a boolean (its variants left the product).
  j = base;
  EXPECT_TRUE(read_case(j).coupling.absorption);
  j["coupling"]["absorption"] = false;
  EXPECT_FALSE(read_case(j).coupling.absorption);
  j["coupling"]["absorption"] = nlohmann::json::object({{"gain", "piston"}});
  EXPECT_NE(error(j).find("case.coupling.absorption: expected true or false"), std::string::npos)
      << error(j);
}

}  // namespace
}  // namespace wavebroker::sph
