// Case files (sph_client/case/case_file.hpp): defaults, the smoothing-length forms, and clear
// errors naming the key for every kind of mistake.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "sph_client/case/case_file.hpp"

namespace wavebroker::sph {
namespace {

nlohmann::json minimal() {
  return nlohmann::json::parse(R"({
    "dp": 0.02,
    "time": {"t_end": 0.5},
    "geometry": {
      "fluid": [{"shape": "box", "lower": [0, 0], "upper": [1, 0.5]}],
      "walls": [{"shape": "tank", "lower": [0, 0], "upper": [2, 1], "layers": 3}]
    }
  })");
}

std::string error_of(const nlohmann::json& j) {
  try {
    read_case(j);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// The defaults are the validated method (case_physics.hpp, docs/decisions.md); the paper's
// Table 2 is the preset "paper"; a key given explicitly wins over either.
TEST(CaseFile, DefaultsAreTheValidatedMethodAndThePaperIsAPreset) {
  const CaseSpec c = read_case(minimal());
  const auto& prm = c.solver.interaction;
  EXPECT_EQ(c.preset, "default");
  EXPECT_DOUBLE_EQ(prm.h, 0.04);  // h = 2 dp (paper table 2)
  EXPECT_DOUBLE_EQ(c.h_over_dp, 2.0);
  EXPECT_DOUBLE_EQ(prm.eos.rho0, 1000.0);
  EXPECT_DOUBLE_EQ(prm.eos.gamma, 7.0);
  EXPECT_DOUBLE_EQ(c.h_swl, 0.5);  // the fluid regions' height
  EXPECT_NEAR(prm.eos.c0, 20.0 * std::sqrt(9.81 * 0.5), 1e-12);  // coefsound 20
  EXPECT_DOUBLE_EQ(prm.viscosity.alpha, 0.005);
  EXPECT_DOUBLE_EQ(prm.visco_bound_factor, 0.0);
  EXPECT_DOUBLE_EQ(prm.delta_sph.delta, 0.1);
  EXPECT_EQ(prm.delta_sph.form, DeltaSph::Form::fourtakas);
  EXPECT_DOUBLE_EQ(c.solver.shifting.coefficient, 2.0);
  EXPECT_DOUBLE_EQ(c.solver.time_step.cfl, 0.2);
  EXPECT_EQ(c.solver.scheme, SolverConfig<2>::Scheme::symplectic);
  EXPECT_DOUBLE_EQ(prm.gravity[1], -9.81);
  EXPECT_FALSE(c.domain_given);
  EXPECT_TRUE(c.warnings.empty());

  auto j = minimal();
  j["preset"] = "paper";  // Table 2: Verlet, h = 2 dp, alpha 0.01, delta-SPH 0.1
  const CaseSpec p = read_case(j);
  EXPECT_EQ(p.preset, "paper");
  EXPECT_DOUBLE_EQ(p.solver.interaction.h, 0.04);
  EXPECT_DOUBLE_EQ(p.solver.interaction.viscosity.alpha, 0.01);
  EXPECT_DOUBLE_EQ(p.solver.interaction.visco_bound_factor, 1.0);
  EXPECT_EQ(p.solver.interaction.delta_sph.form, DeltaSph::Form::molteni_colagrossi);
  EXPECT_DOUBLE_EQ(p.solver.interaction.delta_sph.delta, 0.1);
  EXPECT_FALSE(p.solver.shifting.enabled());
  EXPECT_EQ(p.solver.scheme, SolverConfig<2>::Scheme::verlet);
  j["physics"] = {{"viscosity_alpha", 0.02}};
  j["time"]["scheme"] = "symplectic";
  EXPECT_DOUBLE_EQ(read_case(j).solver.interaction.viscosity.alpha, 0.02);
  EXPECT_EQ(read_case(j).solver.scheme, SolverConfig<2>::Scheme::symplectic);
  j["preset"] = "dualsphysics";
  EXPECT_NE(error_of(j).find("case.preset: unknown preset \"dualsphysics\" (expected default or paper)"),
            std::string::npos)
      << error_of(j);
}

// The switches that lost (docs/decisions.md) are gone: a case that still names one is refused
// with the key's path rather than silently run with something else.
TEST(CaseFile, RemovedSwitchesAreRefused) {
  for (const char* key : {"viscosity_sound_speed", "delta_sph_near_boundary", "wall_correction",
                          "clamp_wall_density", "shifting_free_surface"}) {
    auto j = minimal();
    j["physics"] = {{key, true}};
    EXPECT_NE(error_of(j).find(std::string("case.physics.") + key + ": unknown key"),
              std::string::npos)
        << error_of(j);
  }
}

// Each example writes only what is particular to its scene: leaving out any physics, time or
// smoothing key it gives would change the physics it runs (else the key is the default and
// does not belong in the example).
TEST(CaseFile, ExamplesCarryOnlyWhatIsParticularToTheirScene) {
  for (const char* name : {"dambreak_2d", "flume_2d", "floating_box_2d", "full_flume_2d"}) {
    const std::string path = std::string(WAVEBROKER_ROOT_DIR "/examples/") + name + "/case.json";
    const nlohmann::json j = load_case_json(path);
    const nlohmann::json resolved = resolved_physics(read_case(j).solver);
    int checked = 0;
    for (const char* section : {"physics", "time", "smoothing"}) {
      if (!j.contains(section)) continue;
      for (const auto& [key, value] : j[section].items()) {
        if (std::string(section) == "time" && key == "t_end") continue;  // required
        nlohmann::json stripped = j;
        stripped[section].erase(key);
        if (stripped[section].empty() && std::string(section) == "smoothing") stripped.erase(section);
        EXPECT_NE(resolved_physics(read_case(stripped).solver), resolved)
            << name << ": " << section << "." << key << " is the default";
        ++checked;
      }
    }
    std::printf("%s: %d scene keys, each one differs from the default\n", name, checked);
  }
  // The coupled examples take the default buffer layers, gauge distance and absorption.
  for (const char* name : {"flume_2d", "floating_box_2d"}) {
    const nlohmann::json j =
        load_case_json(std::string(WAVEBROKER_ROOT_DIR "/examples/") + name + "/case.json");
    for (const char* key : {"layers", "gauge_offset", "absorption"})
      EXPECT_FALSE(j["coupling"].contains(key)) << name << ": coupling." << key;
  }
}

// Nonsense that would run silently is refused with the key's path: a fluid region too coarse for
// its dp (the dam break at dp = 1 m: 1 x 2 particles), or fluid outside every tank.
TEST(CaseFile, CoarseOrMisplacedFluidIsRefused) {
  auto j = load_case_json(WAVEBROKER_ROOT_DIR "/examples/dambreak_2d/case.json");
  j["dp"] = 1.0;
  EXPECT_NE(error_of(j).find("case.geometry.fluid[0]: 1 x 2 particles at dp = 1 m: a fluid region "
                             "must be at least 2 particles across"),
            std::string::npos)
      << error_of(j);
  j = minimal();
  j["geometry"]["fluid"][0]["upper"] = {2.5, 0.5};  // the tank ends at x = 2 m
  EXPECT_NE(error_of(j).find("case.geometry.fluid[0]: the region [0, 2.5] x [0, 0.5] m is not "
                             "inside any tank"),
            std::string::npos)
      << error_of(j);
  // No tank (a bed of box walls): nothing encloses the fluid, nothing to check against.
  j["geometry"]["walls"] = nlohmann::json::parse(R"([{"shape": "box", "lower": [0, -0.1], "upper": [3, 0]}])");
  EXPECT_NO_THROW(read_case(j));
}

TEST(CaseFile, SmoothingLengthInEveryForm) {
  auto j = minimal();
  j["smoothing"] = {{"coefh", 1.0}};  // DualSPHysics 2-D: h = coefh sqrt(2) dp
  EXPECT_NEAR(read_case(j).h_over_dp, std::sqrt(2.0), 1e-12);
  j["smoothing"] = {{"h_over_dp", 1.5}};
  EXPECT_NEAR(read_case(j).solver.interaction.h, 0.03, 1e-15);
  j["smoothing"] = {{"h", 0.05}};
  EXPECT_NEAR(read_case(j).h_over_dp, 2.5, 1e-12);
  j["smoothing"] = {{"h", 0.05}, {"coefh", 1.0}};
  EXPECT_NE(error_of(j).find("case.smoothing.h: give exactly one"), std::string::npos) << error_of(j);
  j["smoothing"] = {{"h_over_dp", 9}};
  EXPECT_NE(error_of(j).find("case.smoothing: h/dp"), std::string::npos) << error_of(j);
}

TEST(CaseFile, MistakesNameTheirKey) {
  const auto expect = [](nlohmann::json j, const std::string& needle) {
    const std::string e = error_of(j);
    EXPECT_NE(e.find(needle), std::string::npos) << "got: " << e;
  };
  auto j = minimal();
  j["tim"] = 1;
  expect(j, "case.tim: unknown key");
  j = minimal();
  j.erase("dp");
  expect(j, "case.dp");
  j = minimal();
  j["dp"] = -1;
  expect(j, "case.dp: expected a positive number");
  j = minimal();
  j["dimension"] = 3;
  expect(j, "case.dimension: only 2-D");
  j = minimal();
  j["time"]["scheme"] = "rk4";
  expect(j, "case.time.scheme: unknown value \"rk4\" (expected one of symplectic, verlet)");
  j = minimal();
  j["time"]["cfl"] = 3;
  expect(j, "case.time.cfl");
  j = minimal();
  j["physics"] = {{"c0", 10}, {"coefsound", 20}};
  expect(j, "case.physics.c0: give c0 or coefsound");
  j = minimal();
  j["physics"] = {{"delta_sph_form", "fourtakis"}};
  expect(j, "case.physics.delta_sph_form: unknown value");
  j = minimal();
  j["geometry"]["fluid"][0]["shape"] = "circle";
  expect(j, "case.geometry.fluid[0].shape: unknown shape \"circle\"");
  j = minimal();
  j["geometry"]["walls"][0]["layers"] = 0.5;
  expect(j, "case.geometry.walls[0].layers: expected an integer");
  j = minimal();
  j["geometry"]["walls"][0]["lower"] = {0, "x"};
  expect(j, "case.geometry.walls[0].lower");
  j = minimal();
  j["geometry"]["fluid"] = nlohmann::json::array();
  expect(j, "case.geometry.fluid: expected at least one fluid region");
  j = minimal();
  j["gauges"] = {{{"name", "a"}, {"type", "front"}}, {{"name", "a"}, {"type", "front"}}};
  expect(j, "case.gauges[1].name: \"a\" gives the column \"a\", which is used twice");
  j = minimal();
  j["gauges"] = {{{"name", "v"}, {"type", "velocity"}, {"at", {0.1, 0.1}}},
                 {{"name", "v_u"}, {"type", "front"}}};
  expect(j, "case.gauges[1].name: \"v_u\" gives the column \"v_u\"");
  j = minimal();
  j["gauges"] = {{{"name", "t"}, {"type", "front"}}};
  expect(j, "case.gauges[0].name: \"t\"");
  j = minimal();
  j["geometry"]["fluid"][0]["upper"] = {1, 0};
  expect(j, "case.geometry.fluid[0].upper: expected upper > lower");
  j = minimal();
  j["gauges"] = {{{"name", "a,b"}, {"type", "front"}}};
  expect(j, "case.gauges[0].name");
  j = minimal();
  j["gauges"] = {{{"name", "p"}, {"type", "pressure"}, {"x", 1}}};
  expect(j, "case.gauges[0].x: unknown key");
  j = minimal();
  j["domain"] = {{"lower", {0, 0}}, {"upper", {-1, 1}}};
  expect(j, "case.domain.upper");
  j = minimal();
  j["physics"] = {{"c0", 2.0}};  // far under 10 x sqrt(2 g 0.5) = 31 m/s: a warning, not an error
  EXPECT_EQ(read_case(j).warnings.size(), 1u);
}

TEST(CaseFile, FileErrorsGiveThePathAndPosition) {
  EXPECT_THROW(load_case("/nonexistent/case.json"), InputError);
  const std::string path = testing::TempDir() + "bad_case.json";
  {
    std::ofstream f(path);
    f << "{\n  \"dp\": 0.01,\n  \"time\": {\"t_end\": }\n}\n";
  }
  try {
    load_case(path);
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path + ": not valid JSON"), std::string::npos) << m;
    EXPECT_NE(m.find("line 3"), std::string::npos) << m;
  }
  std::remove(path.c_str());
}

TEST(CaseFile, ShiftingKeysReadAndTheirMistakesNameTheKey) {
  auto j = minimal();
  j["physics"] = {{"shifting", 0.0}};
  EXPECT_FALSE(read_case(j).solver.shifting.enabled());
  j["physics"]["shifting"] = -1.0;
  EXPECT_NE(error_of(j).find("case.physics.shifting"), std::string::npos) << error_of(j);
  // The coupled flume example shifts: the default.
  const CaseSpec flume = load_case(WAVEBROKER_ROOT_DIR "/examples/flume_2d/case.json");
  EXPECT_EQ(flume.solver.shifting.coefficient, 2.0);
  EXPECT_EQ(flume.solver.shifting.threshold<2>(), 1.95);
  EXPECT_NEAR(flume.coupling.gauge_offset, 0.16, 1e-12);  // max(8 dp, 0.4 d) at dp = 0.02 m
}

TEST(CaseFile, TheShippedDamBreakCaseReads) {
  const CaseSpec c = load_case(WAVEBROKER_ROOT_DIR "/examples/dambreak_2d/case.json");
  EXPECT_NEAR(c.h_over_dp, std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(c.geometry.dp, 0.01);
  EXPECT_EQ(c.solver.scheme, SolverConfig<2>::Scheme::verlet);
  EXPECT_EQ(c.solver.interaction.delta_sph.form, DeltaSph::Form::fourtakas);
  // c0 = 20 sqrt(g 2 m) = 88.6 m/s (DualSPHysics logged 88.37 for this case).
  EXPECT_NEAR(c.solver.interaction.eos.c0, 88.59, 0.01);
  ASSERT_FALSE(c.gauges.empty());
  EXPECT_EQ(c.gauges[0].kind, GaugeSpec::Kind::front);
}

}  // namespace
}  // namespace wavebroker::sph

namespace wavebroker::sph {
namespace {

TEST(CaseFile, WavemakerDampingAndTwoWayKeysReadAndTheirMistakesNameTheKey) {
  // The shipped full flume: a piston paddle (Biesel stroke of the paper's wave) and a damping
  // zone.
  const CaseSpec full = load_case(WAVEBROKER_ROOT_DIR "/examples/full_flume_2d/case.json");
  ASSERT_EQ(full.bodies.size(), 1u);
  ASSERT_TRUE(full.bodies[0].motion);
  EXPECT_NEAR(full.bodies[0].motion->stroke(), 0.0806616, 2e-6);
  ASSERT_EQ(full.solver.damping.size(), 1u);
  EXPECT_EQ(full.solver.damping[0].x_begin, 5.0);
  EXPECT_EQ(full.solver.damping[0].beta, 10.0);

  nlohmann::json j = minimal();
  j["bodies"] = nlohmann::json::parse(R"([{"shape": "box", "lower": [0.2, 0.1], "upper": [0.3, 0.2],
      "motion": {"kind": "piston", "H": 0.1, "T": 1.2, "depth": 0.5, "order": 3}}])");
  EXPECT_NE(error_of(j).find("case.bodies[0].motion.order"), std::string::npos) << error_of(j);
  j["bodies"][0]["motion"] = {{"kind", "flap"}};
  EXPECT_NE(error_of(j).find("case.bodies[0].motion.kind: unknown motion \"flap\""), std::string::npos);
  j["bodies"][0]["motion"] = {{"kind", "piston_file"}, {"file", "/nonexistent/paddle.dat"}};
  EXPECT_NE(error_of(j).find("/nonexistent/paddle.dat"), std::string::npos) << error_of(j);
  j["bodies"][0].erase("motion");
  j["bodies"][0]["mass"] = 3.0;
  j["bodies"][0]["damping"] = {{"z", 40.0}, {"theta", 2.0}};
  ASSERT_EQ(read_case(j).bodies[0].damping[1], 40.0);
  j["bodies"][0]["damping"] = {{"z", -1.0}};
  EXPECT_NE(error_of(j).find("case.bodies[0].damping.z"), std::string::npos) << error_of(j);
  j["bodies"][0].erase("damping");
  j["bodies"][0]["motion"] = {{"kind", "piston"}, {"H", 0.1}, {"T", 1.2}, {"depth", 0.5}};
  EXPECT_NE(error_of(j).find("case.bodies[0].mass: a body with a prescribed motion"), std::string::npos);

  j = minimal();
  j["damping"] = nlohmann::json::parse(R"([{"x_begin": 1.0, "x_end": 1.0}])");
  EXPECT_NE(error_of(j).find("case.damping[0].x_end"), std::string::npos) << error_of(j);
  j["damping"] = nlohmann::json::parse(R"([{"x_begin": 0.5, "x_end": 1.0, "beta": -1}])");
  EXPECT_NE(error_of(j).find("case.damping[0].beta"), std::string::npos);

  j = minimal();
  j["coupling"] = nlohmann::json::parse(R"({"depth": 0.4, "inlet_x": 0.0, "outlet_x": 1.0, "dt": 0.01,
      "two_way": {"relax_width": 0.6}})");
  EXPECT_NE(error_of(j).find("case.coupling.two_way.relax_width: expected at most half"), std::string::npos)
      << error_of(j);
  j["coupling"]["two_way"] = {{"relax_width", 0.2}, {"mask", {0.6, 0.4}}};
  EXPECT_NE(error_of(j).find("case.coupling.two_way.mask"), std::string::npos);
  j["coupling"]["two_way"] = {{"relax_width", 0.2}, {"mask", {0.4, 0.6}}, {"spacing", 0.05}};
  const CaseSpec c = read_case(j);
  ASSERT_TRUE(c.coupling.two_way.has_value());
  EXPECT_EQ(c.coupling.two_way->settings.mask_end, 0.6);
  EXPECT_NEAR(c.coupling.two_way->x_end, 1.0 - 8 * 0.02, 1e-12);  // default: WG_out
  EXPECT_NEAR(c.coupling.two_way->x_begin, 8 * 0.02, 1e-12);        // and WG_in
  j["coupling"]["two_way"]["relax_time"] = 0.0;  // nudging is part of the method, not a key
  EXPECT_NE(error_of(j).find("case.coupling.two_way.relax_time: unknown key"), std::string::npos)
      << error_of(j);
  j["coupling"]["two_way"].erase("relax_time");
  j["coupling"]["two_way"]["x_begin"] = 0.0;  // on the threshold the gauge reads low
  EXPECT_NE(error_of(j).find("case.coupling.two_way.x_end: expected inlet_x + 4 dp"), std::string::npos)
      << error_of(j);
  j["coupling"]["two_way"].erase("x_begin");
  j["coupling"]["two_way"]["spacing"] = 1e-6;  // a million positions: one per half particle at most
  EXPECT_NE(error_of(j).find("case.coupling.two_way.spacing: expected 0.5 dp to half"), std::string::npos)
      << error_of(j);
  j["coupling"]["two_way"]["spacing"] = 0.5;  // fewer than 3 positions over 0.68 m
  EXPECT_NE(error_of(j).find("case.coupling.two_way.spacing"), std::string::npos) << error_of(j);
  j["coupling"]["two_way"]["spacing"] = 0.05;
  j["coupling"]["two_way"]["mask"] = {2.0, 3.0};  // beyond the sampled stretch: hides nothing
  EXPECT_NE(error_of(j).find("case.coupling.two_way.mask: expected a mask that overlaps"), std::string::npos)
      << error_of(j);
}

// The coupling block's positions are refused under their own keys; a gauge within 4 dp (2 h) of a
// threshold, whose kernel would reach into the buffer, is refused too.
TEST(CaseFile, CouplingPositionsAreRefusedUnderTheirOwnKeys) {
  nlohmann::json j = minimal();
  j["coupling"] = nlohmann::json::parse(R"({"depth": 0.4, "inlet_x": 0.0, "outlet_x": 1.0, "dt": 0.01})");
  j["coupling"]["z_bed"] = "low";
  EXPECT_NE(error_of(j).find("case.coupling.z_bed"), std::string::npos) << error_of(j);
  j["coupling"]["z_bed"] = 0.0;
  j["coupling"]["outlet_x"] = -1.0;
  EXPECT_NE(error_of(j).find("case.coupling.outlet_x: expected a finite position above inlet_x"),
            std::string::npos)
      << error_of(j);
  j["coupling"]["outlet_x"] = 1.0;
  j["coupling"]["gauges_x"] = {0.5, 0.95};  // 0.05 m = 2.5 dp from the outlet
  EXPECT_NE(error_of(j).find("case.coupling.gauges_x: expected positions in inlet_x + 4 dp .. outlet_x - 4 dp"),
            std::string::npos)
      << error_of(j);
  j["coupling"]["gauges_x"] = {0.08, 0.92};  // exactly 4 dp: accepted
  EXPECT_NO_THROW(read_case(j));
}

// Time-step bounds are refused under the key that is wrong; polygons need 3 points (checked
// before anything reads them).
TEST(CaseFile, TimeBoundsAndShortPolygonsAreRefusedUnderTheirOwnKeys) {
  nlohmann::json j = minimal();
  j["time"]["dt_min"] = 0.01;
  j["time"]["dt_max"] = 0.001;
  EXPECT_NE(error_of(j).find("case.time.dt_min: expected dt_min <= dt_max"), std::string::npos)
      << error_of(j);
  j = minimal();
  j["time"]["cfl"] = 2.0;
  EXPECT_NE(error_of(j).find("case.time.cfl: expected a CFL number in (0, 1]"), std::string::npos)
      << error_of(j);
  j = minimal();
  j["geometry"]["fluid"].push_back({{"shape", "polygon"}, {"points", nlohmann::json::array()}});
  EXPECT_NE(error_of(j).find("case.geometry.fluid[1].points: expected at least 3 points"),
            std::string::npos)
      << error_of(j);
}

// WG_in / WG_out: max(8 dp, 0.4 d) from the thresholds by default (the paper's 8 dp, and 0.4 d,
// the distance the planner validated), or a distance in metres, which a dp override keeps.
TEST(CaseFile, GaugeOffsetDefaultsAndADistanceInMetresWhichADpOverrideKeeps) {
  nlohmann::json j = minimal();
  j["coupling"] = nlohmann::json::parse(R"({"depth": 0.4, "inlet_x": 0.0, "outlet_x": 1.0, "dt": 0.01})");
  EXPECT_NEAR(read_case(j).coupling.gauge_offset, 0.16, 1e-15);  // 0.4 d > 8 dp = 0.16 m
  j["dp"] = 0.04;  // 8 dp = 0.32 m > 0.4 d (the lattice of this case: 0.5 m is 12.5 dp, fine here)
  EXPECT_NEAR(read_case(j).coupling.gauge_offset, 0.32, 1e-15);
  j["dp"] = 0.01;
  EXPECT_NEAR(read_case(j).coupling.gauge_offset, 0.16, 1e-15);
  j["coupling"]["gauge_offset"] = 0.3;  // [m], kept for any dp
  EXPECT_EQ(read_case(j).coupling.gauge_offset, 0.3);
  j["dp"] = 0.02;
  EXPECT_EQ(read_case(j).coupling.gauge_offset, 0.3);
  j["coupling"]["gauge_offset"] = -0.1;
  EXPECT_NE(error_of(j).find("case.coupling.gauge_offset"), std::string::npos) << error_of(j);
  j["coupling"]["gauge_offset"] = 0.5;  // WG_in and WG_out would meet in mid-domain
  EXPECT_NE(error_of(j).find("case.coupling.gauge_offset: expected WG_in and WG_out inside"),
            std::string::npos)
      << error_of(j);
  j["coupling"].erase("gauge_offset");
  j["coupling"]["gauge_offset_dp"] = 8;  // removed: one way to say it
  EXPECT_NE(error_of(j).find("case.coupling.gauge_offset_dp: unknown key"), std::string::npos)
      << error_of(j);
}

TEST(CaseFile, PaddleFileIsReadRelativeToTheCaseFile) {
  const std::string dir = ::testing::TempDir() + "wb_paddle_case";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/paddle.csv") << "t,x\n0,0\n0.5,0.01\n1.0,0.0\n";
  nlohmann::json j = minimal();
  j["bodies"] = nlohmann::json::parse(R"([{"shape": "box", "lower": [0.2, 0.1], "upper": [0.3, 0.2],
      "motion": {"kind": "piston_file", "file": "paddle.csv", "x_column": "x"}}])");
  std::ofstream(dir + "/case.json") << j.dump();
  const CaseSpec c = load_case(dir + "/case.json");
  ASSERT_TRUE(c.bodies[0].motion);
  EXPECT_DOUBLE_EQ(c.bodies[0].motion->displacement(0.25), 0.005);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wavebroker::sph
