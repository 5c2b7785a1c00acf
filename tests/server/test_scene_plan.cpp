// `wavebroker plan` (server/scene_plan.hpp): its proposals for the paper's scenes against what
// the paper used, the theory choice, the cost estimate against this project's measured run, and
// clear errors.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "server/scene_plan.hpp"

namespace wavebroker::server {
namespace {

using ::testing::HasSubstr;

nlohmann::json paper_box() {
  return nlohmann::json::parse(R"({"wave": {"H": 0.1, "T": 1.2, "depth": 0.4},
      "structure": {"x": 5.5, "length": 0.3, "draft": 0.1, "floating": true}})");
}

TEST(ScenePlan, ThePapersFloatingBoxGetsThePapersResolutionAndDomain) {
  const nlohmann::json p = plan_scene(paper_box());
  // The paper (section 5): dp = 0.01 m, SPH from x = 4.0 m, 6.12 m long, 8 layers.
  EXPECT_DOUBLE_EQ(p["sph"]["dp"].get<double>(), 0.01);
  EXPECT_NEAR(p["sph"]["inlet_x"].get<double>(), 4.0, 0.15);
  EXPECT_NEAR(p["sph"]["length"].get<double>(), 6.12, 0.1 * 6.12);
  EXPECT_EQ(p["sph"]["layers"], 8);
  // WG_in / WG_out at 0.4 d = 0.16 m, not the paper's 8 dp = 0.08 m: at dp = 0.01 m the flume's
  // K_D fell to 0.92 by WG_out with 0.08 m and stayed within 0.97-1.01 with 0.16 m (periods 7-10).
  EXPECT_EQ(p["sph"]["gauge_offset_dp"], 16);
  EXPECT_NEAR(p["sph"]["gauge_offset"].get<double>(), 0.16, 1e-12);
  EXPECT_NEAR(p["sph"]["gauges_x"][0].get<double>(), p["sph"]["inlet_x"].get<double>() + 0.16, 1e-12);
  EXPECT_NEAR(p["sph"]["gauges_x"][1].get<double>(), p["sph"]["outlet_x"].get<double>() - 0.16, 1e-12);
  EXPECT_EQ(p["theory"]["kind"], "stokes5");  // H/H_max 0.44: beyond what Stokes 2/3 carry well
  EXPECT_EQ(p["theory"]["cheaper_rejected"].size(), 3u);
  EXPECT_FALSE(p["coupling"]["two_way"].get<bool>());  // the paper: one-way is enough here
  EXPECT_NEAR(p["coupling"]["dt"].get<double>(), 0.01, 1e-12);
  // The FNPF grid validated for this wave (dx 0.05 m, dt 0.012 s).
  EXPECT_NEAR(p["fnpf"]["dx"].get<double>(), 0.05, 0.003);
  EXPECT_NEAR(p["fnpf"]["dt"].get<double>(), 0.012, 1e-12);
  EXPECT_LT(p["fnpf"]["x0"].get<double>(), p["sph"]["inlet_x"].get<double>() - 1.9);
  // Cost against the measured run (dp 0.01 m, 6.12 m: 28,188 particles, 184 s per simulated
  // second on 2 threads): the same cost per particle within 15 %.
  const double per_particle = p["estimate"]["wall_s_per_simulated_second"].get<double>() /
                              p["estimate"]["particles"].get<double>();
  EXPECT_NEAR(per_particle / (184.0 / 28188.0), 1.0, 0.15);
}

TEST(ScenePlan, ScreeningAnEmptyFlumeAndACheaperTheoryForASmallWave) {
  nlohmann::json s = nlohmann::json::parse(R"({"wave": {"H": 0.1, "T": 1.2, "depth": 0.4},
      "x_interest": 2.0, "accuracy": "screening"})");
  const nlohmann::json p = plan_scene(s);
  EXPECT_DOUBLE_EQ(p["sph"]["dp"].get<double>(), 0.02);  // H/5, as examples/flume_2d
  EXPECT_EQ(p["sph"]["gauge_offset_dp"], 8);  // 8 dp = 0.16 m is already 0.4 d
  EXPECT_NEAR(p["sph"]["length_in_wavelengths"].get<double>(), 2.0, 0.02);
  EXPECT_NEAR(p["sph"]["inlet_x"].get<double>() + p["sph"]["outlet_x"].get<double>(), 4.0, 0.03);
  s["wave"]["H"] = 0.01;  // H/H_max 0.04, Ursell 0.6: linear theory is enough
  EXPECT_EQ(plan_scene(s)["theory"]["kind"], "airy");
  s["structure"] = {{"x", 2.0}, {"length", 0.3}, {"draft", 0.1}, {"extracts_energy", true}};
  s.erase("x_interest");
  EXPECT_TRUE(plan_scene(s)["coupling"]["two_way"].get<bool>());
}

TEST(ScenePlan, PromisesOnlyWhatHasBeenMeasured) {
  // screening and paper promise the incident wave's K_D and RMS error (what
  // the plan_check validation scenario runs and checks) where kd >= 1.2; fine has not been measured and
  // promises nothing.
  nlohmann::json s = nlohmann::json::parse(R"({"wave": {"H": 0.1, "T": 1.2, "depth": 0.4}})");
  for (const char* level : {"screening", "paper"}) {
    s["accuracy"] = level;
    const nlohmann::json e = plan_scene(s)["accuracy"]["expected"];
    EXPECT_EQ(e["K_D"], nlohmann::json({0.90, 1.10})) << level;
    EXPECT_EQ(e["eta_rms_over_H"].get<double>(), 0.06) << level;
  }
  s["accuracy"] = "fine";
  EXPECT_TRUE(plan_scene(s)["accuracy"]["expected"].is_null());
  // The cost scales with the machine's throughput, given in the spec.
  const double base = plan_scene(s)["estimate"]["wall_s"].get<double>();
  s["throughput"] = 0.75e6;
  EXPECT_NEAR(plan_scene(s)["estimate"]["wall_s"].get<double>(), 2.0 * base, 1e-9 * base);
  // kd 0.86: running its proposal lost 18 % of the height by WG_out (plan_check.md)
  s = nlohmann::json::parse(R"({"wave": {"H": 0.2, "T": 2.0, "depth": 0.6}, "accuracy": "screening"})");
  EXPECT_TRUE(plan_scene(s)["accuracy"]["expected"].is_null());
  // H/H_max 0.6 at kd 1.3: K_D fell to 0.87 (stability_map.md)
  s = nlohmann::json::parse(R"({"wave": {"H": 0.1348, "T": 1.199, "depth": 0.4}, "accuracy": "screening"})");
  EXPECT_TRUE(plan_scene(s)["accuracy"]["expected"].is_null());
}

TEST(ScenePlan, BadScenesNameTheKey) {
  const auto error = [](nlohmann::json j) {
    try {
      plan_scene(j);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  nlohmann::json j = paper_box();
  j["wave"]["H"] = 0.35;  // H/d 0.875
  EXPECT_THAT(error(j), HasSubstr("plan.wave.H: the wave breaks"));
  j = paper_box();
  j["accuracy"] = "best";
  EXPECT_THAT(error(j), HasSubstr("plan.accuracy"));
  j = paper_box();
  j["structure"]["width"] = 1.0;
  EXPECT_THAT(error(j), HasSubstr("plan.structure.width: unknown key"));
  j = paper_box();
  j["wave"].erase("T");
  EXPECT_THAT(error(j), HasSubstr("plan.wave.T"));
}

}  // namespace
}  // namespace wavebroker::server
