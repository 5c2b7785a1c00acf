#include "server/scene_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <fmt/format.h>

#include "common/input_error.hpp"
#include "common/json_fields.hpp"
#include "wave_theory/dispersion.hpp"
#include "wave_sources/validity.hpp"

namespace wavebroker::server {

namespace {

// Throughput on 2 threads [particle-steps/s], the spec's "throughput" by default: 1.46-1.62 M
// at 28,188 particles on the machine of 2026-12-18; 0.95-1.18 M at 4,494-28,188 on that of
// 2026-12-21 (the same kind of 2-core machine): the machine matters more than the count.
constexpr double kThroughput = 1.5e6;
constexpr double kStepFactor = 1.07;    // measured steps / CFL estimate at dp = 0.01 m
constexpr int kLayers = 8, kGaugeDp = 8, kBedLayers = 4;
// WG_in / WG_out at least this far from the thresholds, as a fraction of the depth: the zones'
// near field (the paper's "transitional effects") reaches a distance set by the flow, not by dp.
// In the flume (d = 0.4 m) the gauges at 0.08 m lost K_D 0.92 by WG_out at dp = 0.01 m, at
// 0.16 m = 0.4 d kept 0.97-1.01 over periods 7-10 (docs/validation/open_boundaries.md).
constexpr double kGaugeDepths = 0.4;
// The incident wave's accuracy at the "screening" and "paper" levels (measured: K_D 0.93-1.02,
// RMS 0.038 H at H/dp = 5; K_D 0.97-1.01 at H/dp = 10 with the gauges at 0.4 d over periods 7-10,
// 0.92 at 8 dp; both dp 0.89-1.01 over later periods), with a margin for other waves.
constexpr double kPromisedKd[2] = {0.90, 1.10};
constexpr double kPromisedRms = 0.06;
constexpr double kPromisedKdMin = 1.2, kPromisedSteepMax = 0.45;

double positive(const JsonFields& f, const char* key) {
  const double v = f.number(key);
  if (!(v > 0.0) || !std::isfinite(v)) f.fail(key, "expected a positive number");
  return v;
}

// Largest dp <= want that divides the depth into whole layers.
double lattice_dp(double want, double depth) { return depth / std::ceil(depth / want - 1e-9); }

double round_to(double v, double step) { return std::round(v / step) * step; }

}  // namespace

nlohmann::json plan_scene(const nlohmann::json& spec, double g) {
  const JsonFields f(spec, "plan");
  f.only({"wave", "structure", "x_interest", "accuracy", "duration", "throughput", "description"});
  const JsonFields w(f.object("wave"), "plan.wave");
  const bool irregular = w.has("Hs");
  w.only(irregular ? std::initializer_list<std::string_view>{"Hs", "Tp", "depth"}
                   : std::initializer_list<std::string_view>{"H", "T", "depth"});
  const double H = positive(w, irregular ? "Hs" : "H");
  const double T = positive(w, irregular ? "Tp" : "T");
  const double d = positive(w, "depth");
  const double k = waves::solve_dispersion(2.0 * std::numbers::pi / T, d, g);
  const double L = 2.0 * std::numbers::pi / k;
  if (H / d > 0.78 || H / L > 0.142 * std::tanh(k * d)) {
    w.fail(irregular ? "Hs" : "H", "the wave breaks (H/d > 0.78 or Miche's limit): no steady theory, "
                                   "and the SPH domain would have to hold the breaking");
  }

  nlohmann::json plan;
  plan["wave"] = {{irregular ? "Hs" : "H", H}, {irregular ? "Tp" : "T", T}, {"depth", d},
                  {"wavelength", L}, {"kd", k * d}, {"ursell", H * L * L / (d * d * d)},
                  {"H_over_Hmax", H / waves::highest_wave(L, d)}};

  // Theory: the cheapest one the project's advice accepts.
  nlohmann::json theory;
  if (irregular) {
    theory = {{"kind", "irregular"}, {"why", "an irregular sea: linear superposition of a JONSWAP spectrum"}};
  } else {
    nlohmann::json rejected = nlohmann::json::array();
    for (const char* kind : {"airy", "stokes2", "stokes3", "stokes5", "streamfunction"}) {
      const auto warnings = waves::validity_warnings(
          {{"kind", kind}, {"H", H}, {"wavelength", L}, {"depth", d}});
      if (warnings.empty() || std::string(kind) == "streamfunction") {
        theory = {{"kind", kind},
                  {"why", fmt::format("the cheapest theory without a validity warning (Ursell {:.3g}, "
                                      "H/H_max {:.3g})", H * L * L / (d * d * d),
                                      H / waves::highest_wave(L, d))},
                  {"cheaper_rejected", rejected}};
        break;
      }
      rejected.push_back({{"kind", kind}, {"why", warnings.front()}});
    }
  }
  plan["theory"] = theory;

  // Structure and resolution.
  const std::string accuracy = f.string_or("accuracy", "paper");
  double per = 0.0;
  if (accuracy == "screening") {
    per = 5.0;
  } else if (accuracy == "paper") {
    per = 10.0;
  } else if (accuracy == "fine") {
    per = 20.0;
  } else {
    f.fail("accuracy", "expected \"screening\", \"paper\" or \"fine\"");
  }
  double x_front = 0.0, x_back = 0.0, smallest = std::numeric_limits<double>::infinity();
  bool floating = false, extracts = false, structure = false;
  if (f.has("structure")) {
    structure = true;
    const JsonFields s(f.object("structure"), "plan.structure");
    s.only({"x", "length", "draft", "floating", "extracts_energy"});
    const double x = s.number("x");
    if (!std::isfinite(x)) s.fail("x", "expected a finite number [m]");
    const double len = positive(s, "length");
    const double draft = positive(s, "draft");
    const auto flag = [&](const char* key) {
      if (!s.has(key)) return false;
      const auto& v = s.any(key);
      if (!v.is_boolean()) s.fail(key, "expected true or false");
      return v.get<bool>();
    };
    floating = flag("floating");
    extracts = flag("extracts_energy");
    x_front = x - 0.5 * len;
    x_back = x + 0.5 * len;
    smallest = std::min(len, draft);
  } else {
    const double x = f.number_or("x_interest", 0.0);
    if (!std::isfinite(x)) f.fail("x_interest", "expected a finite number [m]");
    x_front = x - 0.25 * L;  // 2 L around it: 0.75 L + 0.5 L + 0.75 L
    x_back = x + 0.25 * L;
  }
  const double dp = lattice_dp(std::min(H / per, smallest / per), d);
  const double h = 2.0 * dp;

  const double x_in = round_to(x_front - 0.75 * L, dp);
  const double x_out = round_to(x_back + (structure ? 1.0 : 0.75) * L + (floating ? L : 0.0), dp);
  const double length = x_out - x_in;
  const int gauge_dp = std::max(kGaugeDp, static_cast<int>(std::ceil(kGaugeDepths * d / dp - 1e-9)));
  const double gauge_offset = gauge_dp * dp;
  nlohmann::json gauges = nlohmann::json::array();
  gauges.push_back(x_in + gauge_offset);
  gauges.push_back(x_out - gauge_offset);
  plan["sph"] = {
      {"dp", dp}, {"h", h}, {"inlet_x", x_in}, {"outlet_x", x_out}, {"length", length},
      {"length_in_wavelengths", length / L}, {"layers", kLayers}, {"gauge_offset_dp", gauge_dp},
      {"gauge_offset", gauge_offset}, {"gauges_x", gauges},
      {"why", "dp = min(H, smallest structure dimension) / " + std::to_string(static_cast<int>(per)) +
                  " (accuracy \"" + accuracy + "\"), on the depth's lattice; inlet 0.75 L before the "
                  "structure, outlet 1 L behind it" + (floating ? " + 1 L of drift" : "") +
                  "; 8 buffer layers (flume sweep); WG_in/WG_out 8 dp inside them, at least 0.4 depth "
                  "(at dp = 0.01 m in the 0.4 m flume 0.08 m lost K_D 0.92 by WG_out, 0.16 m kept "
                  "0.97-1.01 over periods 7-10)"}};

  // FNPF far field: generation 2 L ending 1 L before the inlet (1 L gave 0.8 H at the inlet),
  // absorption 3 L from 2 L after the outlet (the validated 20 m flume's proportions).
  const double fx0 = round_to(x_in - 3.0 * L, 0.01);
  const double fx1 = round_to(x_out + 5.0 * L, 0.01);
  const double dx = L / 40.0, fdt = T / 100.0;
  const nlohmann::json target = irregular
                                    ? nlohmann::json{{"kind", "irregular"}, {"Hs", H}, {"Tp", T}}
                                    : nlohmann::json{{"kind", "streamfunction"}, {"H", H}, {"T", T}};
  plan["fnpf"] = {{"kind", "fnpf"}, {"x0", fx0}, {"length", fx1 - fx0}, {"dx", dx}, {"levels", 9},
                  {"dt", fdt}, {"generation", {{"x_begin", fx0}, {"x_end", fx0 + 2.0 * L}}},
                  {"absorption", {{"x_begin", fx1 - 3.0 * L}, {"x_end", fx1}}}, {"ramp", 2.0 * T},
                  {"target", target}};
  plan["source_advice"] =
      "over a flat bed with a regular wave the analytic theory above is enough at the inlet "
      "(broker cost 2-6 us a step against milliseconds for the FNPF model); use the fnpf source "
      "for bathymetry, measured or irregular far fields, and for two-way coupling";

  const double dt_c = T / 120.0;
  plan["coupling"] = {{"dt", dt_c}, {"two_way", extracts},
                      {"why", extracts ? "the structure takes energy out of the wave: two-way carries "
                                         "the reduced wave on in the FNPF domain (paper section 5)"
                                       : "one-way: nothing downstream needs the structure's effect "
                                         "(the paper's advice; two-way was not more accurate there)"}};

  // What the level promises for the incident wave in the SPH domain, where it has been measured.
  // Only where running proposals bore it out: kd >= kPromisedKdMin and H/H_max <=
  // kPromisedSteepMax (K_D 0.91-1.05 at kd 1.30 and 1.37, H/H_max 0.37-0.44; at kd 0.86 the
  // wave fell to K_D 0.82 by WG_out, at H/H_max 0.6 to 0.80-0.87: plan_check.md, stability_map.md).
  const double steep = H / waves::highest_wave(L, d);
  const bool promised = per <= 10.0 && k * d >= kPromisedKdMin && steep <= kPromisedSteepMax;
  plan["accuracy"] = {
      {"level", accuracy},
      {"expected", promised ? nlohmann::json{{"K_D", {kPromisedKd[0], kPromisedKd[1]}},
                                             {"eta_rms_over_H", kPromisedRms}}
                            : nlohmann::json(nullptr)},
      {"why", promised
                  ? "the incident wave at the SPH gauges: K_D (wave height over the target's) and "
                    "the RMS eta error over H; measured 0.93-1.02 and 0.038 H at H/dp = 5 (flume "
                    "sweep), K_D 0.97-1.01 at H/dp = 10 with the gauges at 0.4 d over periods 7-10 "
                    "(0.89-1.01 over periods 11-30 at both dp: the incident wave decays along the "
                    "domain; docs/validation/open_boundaries.md); running "
                    "proposals: K_D 0.91-1.05, RMS 0.028-0.043 H at kd 1.30 and 1.37 "
                    "(docs/validation/plan_check.md). A structure's motions are not promised (the "
                    "paper's box: heave RMS 0.021 m at H/5, 0.011 m at H/10)"
                  : per > 10.0 ? "not measured at this level: nothing promised"
                  : k * d < kPromisedKdMin
                      ? "nothing promised below kd = 1.2: the proposal for kd = 0.86 (H = 0.2 m, T = "
                        "2 s, d = 0.6 m) lost 18 % of the wave height by WG_out (K_D 0.82, RMS "
                        "0.064 H; docs/validation/plan_check.md)"
                      : "nothing promised above H/H_max = 0.45: the proposals at H/H_max 0.6 kept "
                        "K_D 0.80-0.87 at worst (RMS 0.047-0.070 H), steeper ones 0.57-0.74 "
                        "(docs/stability_map.md)"}};

  // Cost.
  const double duration = f.number_or("duration", 20.0 * T);
  if (!(duration > 0.0) || !std::isfinite(duration)) f.fail("duration", "expected a positive number [s]");
  const double fluid = length * d / (dp * dp);
  const double bed = kBedLayers * (length + 2.0 * kLayers * dp + 0.8) / dp;
  const double buffers = 2.0 * kLayers * d / dp;
  const double body = structure ? (x_back - x_front) * std::min(smallest * 2.0, d) / (dp * dp) : 0.0;
  const double particles = fluid + bed + buffers + body;
  const double c0 = 20.0 * std::sqrt(g * d);
  const double steps = kStepFactor / (0.2 * h / c0);
  const double throughput = f.number_or("throughput", kThroughput);
  if (!(throughput > 0.0) || !std::isfinite(throughput)) {
    f.fail("throughput", "expected a positive number [particle-steps/s on your machine]");
  }
  const double s_per_s = particles * steps / throughput;
  plan["estimate"] = {{"particles", std::lround(particles)},
                      {"fluid_particles", std::lround(fluid)},
                      {"steps_per_simulated_second", std::lround(steps)},
                      {"wall_s_per_simulated_second", s_per_s},
                      {"duration", duration},
                      {"wall_s", s_per_s * duration},
                      {"throughput", throughput},
                      {"from", "the throughput (default 1.5 M particle-steps/s, measured on 2 threads "
                               "here; 0.95-1.18 M on a slower day: give your machine's as "
                               "\"throughput\") and 1.07 x the CFL step count "
                               "(docs/validation/two_way_and_full_flume.md, plan_check.md)"}};
  return plan;
}

std::string plan_summary(const nlohmann::json& p) {
  char buf[1024];
  const auto& s = p["sph"];
  const auto& e = p["estimate"];
  std::snprintf(buf, sizeof buf,
                "theory: %s (%s)\n"
                "SPH: dp = %.4g m, x = %.4g .. %.4g m (%.3g m, %.2f wavelengths), %d buffer layers, "
                "gauges %.3g m (%d dp) inside\n"
                "FNPF: x = %.4g .. %.4g m, dx = %.4g m, dt = %.4g s; coupling dt = %.4g s, %s\n"
                "estimate: %ld particles, %.0f s wall per simulated second, %.0f s for %.4g s\n",
                p["theory"]["kind"].get<std::string>().c_str(), p["theory"]["why"].get<std::string>().c_str(),
                s["dp"].get<double>(), s["inlet_x"].get<double>(), s["outlet_x"].get<double>(),
                s["length"].get<double>(), s["length_in_wavelengths"].get<double>(), s["layers"].get<int>(),
                s["gauge_offset"].get<double>(), s["gauge_offset_dp"].get<int>(), p["fnpf"]["x0"].get<double>(),
                p["fnpf"]["x0"].get<double>() + p["fnpf"]["length"].get<double>(), p["fnpf"]["dx"].get<double>(),
                p["fnpf"]["dt"].get<double>(), p["coupling"]["dt"].get<double>(),
                p["coupling"]["two_way"].get<bool>() ? "two-way" : "one-way", e["particles"].get<long>(),
                e["wall_s_per_simulated_second"].get<double>(), e["wall_s"].get<double>(),
                e["duration"].get<double>());
  return buf;
}

}  // namespace wavebroker::server
