#include "server/scene_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "common/input_error.hpp"
#include "common/json_fields.hpp"
#include "wave_sources/validity.hpp"
#include "wave_theory/dispersion.hpp"

namespace wavebroker::server {

namespace {

constexpr double kStepFactor = 1.07;  // the variable step's count over the CFL estimate
constexpr int kLayers = 8, kGaugeDp = 8, kBedLayers = 4;
constexpr double kGaugeDepths = 0.4;  // WG_in / WG_out at least this fraction of d inside
// What "screening" and "paper" promise for the incident wave, and where (header, "accuracy").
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

/// The wave of the spec and what follows from it.
struct PlanWave {
  bool irregular = false;
  double H = 0.0, T = 0.0, d = 0.0, k = 0.0, L = 0.0;  // [m], [s], [m], [rad/m], [m]
};

PlanWave read_wave(const JsonFields& f, double g) {
  const JsonFields w(f.object("wave"), "plan.wave");
  PlanWave p;
  p.irregular = w.has("Hs");
  w.only(p.irregular ? std::initializer_list<std::string_view>{"Hs", "Tp", "depth"}
                     : std::initializer_list<std::string_view>{"H", "T", "depth"});
  p.H = positive(w, p.irregular ? "Hs" : "H");
  p.T = positive(w, p.irregular ? "Tp" : "T");
  p.d = positive(w, "depth");
  p.k = waves::solve_dispersion(2.0 * std::numbers::pi / p.T, p.d, g);
  p.L = 2.0 * std::numbers::pi / p.k;
  if (p.H / p.d > 0.78 || p.H / p.L > 0.142 * std::tanh(p.k * p.d)) {
    w.fail(p.irregular ? "Hs" : "H", "the wave breaks (H/d > 0.78 or Miche's limit): no steady theory, "
                                     "and the SPH domain would have to hold the breaking");
  }
  return p;
}

// The cheapest theory the project's advice accepts.
nlohmann::json plan_theory(const PlanWave& w) {
  if (w.irregular) {
    return {{"kind", "irregular"}, {"why", "an irregular sea: linear superposition of a JONSWAP spectrum"}};
  }
  nlohmann::json rejected = nlohmann::json::array();
  for (const char* kind : {"airy", "stokes2", "stokes3", "stokes5", "streamfunction"}) {
    const auto warnings = waves::validity_warnings(
        {{"kind", kind}, {"H", w.H}, {"wavelength", w.L}, {"depth", w.d}});
    if (warnings.empty() || std::string(kind) == "streamfunction") {
      return {{"kind", kind},
              {"why", fmt::format("the cheapest theory without a validity warning (Ursell {:.3g}, "
                                  "H/H_max {:.3g})", w.H * w.L * w.L / (w.d * w.d * w.d),
                                  w.H / waves::highest_wave(w.L, w.d))},
              {"cheaper_rejected", rejected}};
    }
    rejected.push_back({{"kind", kind}, {"why", warnings.front()}});
  }
  return {};
}

/// What the structure (or the point of interest) asks of the domain.
struct PlanStructure {
  bool present = false, floating = false, extracts = false;
  double x_front = 0.0, x_back = 0.0;                      // [m]
  double smallest = std::numeric_limits<double>::infinity();  // [m] its smallest dimension
};

PlanStructure read_structure(const JsonFields& f, double L) {
  PlanStructure p;
  if (!f.has("structure")) {
    const double x = f.number_or("x_interest", 0.0);
    p.x_front = x - 0.25 * L;  // 2 L around it: 0.75 L + 0.5 L + 0.75 L
    p.x_back = x + 0.25 * L;
    return p;
  }
  const JsonFields s(f.object("structure"), "plan.structure");
  s.only({"x", "length", "draft", "floating", "extracts_energy"});
  const auto flag = [&](const char* key) {
    if (!s.has(key)) return false;
    const auto& v = s.any(key);
    if (!v.is_boolean()) s.fail(key, "expected true or false");
    return v.get<bool>();
  };
  const double x = s.number("x"), len = positive(s, "length"), draft = positive(s, "draft");
  p.present = true;
  p.floating = flag("floating");
  p.extracts = flag("extracts_energy");
  p.x_front = x - 0.5 * len;
  p.x_back = x + 0.5 * len;
  p.smallest = std::min(len, draft);
  return p;
}

double resolution(const JsonFields& f, std::string& accuracy) {
  accuracy = f.string_or("accuracy", "paper");
  if (accuracy == "screening") return 5.0;
  if (accuracy == "paper") return 10.0;
  if (accuracy == "fine") return 20.0;
  f.fail("accuracy", "expected \"screening\", \"paper\" or \"fine\"");
}

nlohmann::json plan_sph(const PlanWave& w, const PlanStructure& st, double per, const std::string& accuracy) {
  const double dp = lattice_dp(std::min(w.H / per, st.smallest / per), w.d);
  const double x_in = round_to(st.x_front - 0.75 * w.L, dp);
  const double x_out = round_to(st.x_back + (st.present ? 1.0 : 0.75) * w.L + (st.floating ? w.L : 0.0), dp);
  const int gauge_dp = std::max(kGaugeDp, static_cast<int>(std::ceil(kGaugeDepths * w.d / dp - 1e-9)));
  const double gauge_offset = gauge_dp * dp;
  return {{"dp", dp}, {"h", 2.0 * dp}, {"inlet_x", x_in}, {"outlet_x", x_out}, {"length", x_out - x_in},
          {"length_in_wavelengths", (x_out - x_in) / w.L}, {"layers", kLayers},
          {"gauge_offset_dp", gauge_dp}, {"gauge_offset", gauge_offset},
          {"gauges_x", {x_in + gauge_offset, x_out - gauge_offset}},
          {"why", fmt::format("dp = min(H, smallest structure dimension) / {} (accuracy \"{}\"), on the "
                              "depth's lattice; inlet 0.75 L before the structure, outlet 1 L behind "
                              "it{}; {} buffer layers; WG_in/WG_out {} dp inside them (at least {} dp and 0.4 d)",
                              static_cast<int>(per), accuracy, st.floating ? " + 1 L of drift" : "",
                              kLayers, gauge_dp, kGaugeDp)}};
}

// The FNPF far field: generation 2 L ending 1 L before the inlet, absorption 3 L from 2 L after
// the outlet.
nlohmann::json plan_fnpf(const PlanWave& w, double x_in, double x_out) {
  const double fx0 = round_to(x_in - 3.0 * w.L, 0.01), fx1 = round_to(x_out + 5.0 * w.L, 0.01);
  const nlohmann::json target = w.irregular
                                    ? nlohmann::json{{"kind", "irregular"}, {"Hs", w.H}, {"Tp", w.T}}
                                    : nlohmann::json{{"kind", "streamfunction"}, {"H", w.H}, {"T", w.T}};
  return {{"kind", "fnpf"}, {"x0", fx0}, {"length", fx1 - fx0}, {"dx", w.L / 40.0}, {"levels", 9},
          {"dt", w.T / 100.0}, {"generation", {{"x_begin", fx0}, {"x_end", fx0 + 2.0 * w.L}}},
          {"absorption", {{"x_begin", fx1 - 3.0 * w.L}, {"x_end", fx1}}}, {"ramp", 2.0 * w.T},
          {"target", target}};
}

nlohmann::json plan_accuracy(const PlanWave& w, double per, const std::string& accuracy) {
  const bool promised = per <= 10.0 && w.k * w.d >= kPromisedKdMin &&
                        w.H / waves::highest_wave(w.L, w.d) <= kPromisedSteepMax;
  const char* why = promised ? "the incident wave at the SPH gauges: K_D (its height over the "
                               "target's) and the RMS eta error over H, in the range where run "
                               "proposals met them; a structure's motions are not promised"
                    : per > 10.0 ? "not measured at this level: nothing promised"
                    : w.k * w.d < kPromisedKdMin
                        ? "nothing promised below kd = 1.2: the incident wave loses height across "
                          "the domain there"
                        : "nothing promised above H/H_max = 0.45: steep waves lose height across "
                          "the domain";
  return {{"level", accuracy},
          {"expected", promised ? nlohmann::json{{"K_D", {kPromisedKd[0], kPromisedKd[1]}},
                                                 {"eta_rms_over_H", kPromisedRms}}
                                : nlohmann::json(nullptr)},
          {"why", why}};
}

nlohmann::json plan_estimate(const JsonFields& f, const PlanWave& w, const PlanStructure& st,
                             const nlohmann::json& sph, double g) {
  const double dp = sph["dp"], length = sph["length"], h = 2.0 * dp;
  const double duration = f.number_or("duration", 20.0 * w.T);
  if (!(duration > 0.0)) f.fail("duration", "expected a positive number [s]");
  const double fluid = length * w.d / (dp * dp);
  const double bed = kBedLayers * (length + 2.0 * kLayers * dp + 0.8) / dp;
  const double buffers = 2.0 * kLayers * w.d / dp;
  const double body = st.present ? (st.x_back - st.x_front) * std::min(st.smallest * 2.0, w.d) / (dp * dp) : 0.0;
  const double particles = fluid + bed + buffers + body;
  const double steps = kStepFactor / (0.2 * h / (20.0 * std::sqrt(g * w.d)));
  const double throughput = f.number_or("throughput", kDefaultThroughput);
  if (!(throughput > 0.0)) f.fail("throughput", "expected a positive number [particle-steps/s on your machine]");
  const double s_per_s = particles * steps / throughput;
  return {{"particles", std::lround(particles)},
          {"fluid_particles", std::lround(fluid)},
          {"steps_per_simulated_second", std::lround(steps)},
          {"wall_s_per_simulated_second", s_per_s},
          {"duration", duration},
          {"wall_s", s_per_s * duration},
          {"throughput", throughput},
          {"from", "the throughput (default: 2 threads of a 2-core workstation; give your "
                   "machine's as \"throughput\") and 1.07 x the CFL step count"}};
}

}  // namespace

nlohmann::json plan_scene(const nlohmann::json& spec, double g) {
  const JsonFields f(spec, "plan");
  f.only({"wave", "structure", "x_interest", "accuracy", "duration", "throughput", "description"});
  const PlanWave w = read_wave(f, g);
  nlohmann::json plan;
  plan["wave"] = {{w.irregular ? "Hs" : "H", w.H}, {w.irregular ? "Tp" : "T", w.T}, {"depth", w.d},
                  {"wavelength", w.L}, {"kd", w.k * w.d}, {"ursell", w.H * w.L * w.L / (w.d * w.d * w.d)},
                  {"H_over_Hmax", w.H / waves::highest_wave(w.L, w.d)}};
  plan["theory"] = plan_theory(w);
  std::string accuracy;
  const double per = resolution(f, accuracy);
  const PlanStructure st = read_structure(f, w.L);
  plan["sph"] = plan_sph(w, st, per, accuracy);
  plan["fnpf"] = plan_fnpf(w, plan["sph"]["inlet_x"], plan["sph"]["outlet_x"]);
  plan["source_advice"] =
      "over a flat bed with a regular wave the analytic theory above is enough at the inlet (it "
      "costs the broker microseconds a step, the FNPF model milliseconds); use the fnpf source for "
      "bathymetry, measured or irregular far fields, and for two-way coupling";
  plan["coupling"] = {{"dt", w.T / 120.0}, {"two_way", st.extracts},
                      {"why", st.extracts ? "the structure takes energy out of the wave: two-way carries "
                                            "the reduced wave on in the FNPF domain (paper section 5)"
                                          : "one-way: nothing downstream needs the structure's effect "
                                            "(the paper's advice)"}};
  plan["accuracy"] = plan_accuracy(w, per, accuracy);
  plan["estimate"] = plan_estimate(f, w, st, plan["sph"], g);
  return plan;
}

std::string plan_summary(const nlohmann::json& p) {
  const auto& s = p["sph"];
  const auto& e = p["estimate"];
  const auto& fn = p["fnpf"];
  return fmt::format(
      "theory: {} ({})\n"
      "SPH: dp = {:.4g} m, x = {:.4g} .. {:.4g} m ({:.3g} m, {:.2f} wavelengths), {} buffer layers, "
      "gauges {:.3g} m ({} dp) inside\n"
      "FNPF: x = {:.4g} .. {:.4g} m, dx = {:.4g} m, dt = {:.4g} s; coupling dt = {:.4g} s, {}\n"
      "estimate: {} particles, {:.0f} s wall per simulated second, {:.0f} s for {:.4g} s\n",
      p["theory"]["kind"].get<std::string>(), p["theory"]["why"].get<std::string>(), s["dp"].get<double>(),
      s["inlet_x"].get<double>(), s["outlet_x"].get<double>(), s["length"].get<double>(),
      s["length_in_wavelengths"].get<double>(), s["layers"].get<int>(), s["gauge_offset"].get<double>(),
      s["gauge_offset_dp"].get<int>(), fn["x0"].get<double>(), fn["x0"].get<double>() + fn["length"].get<double>(),
      fn["dx"].get<double>(), fn["dt"].get<double>(), p["coupling"]["dt"].get<double>(),
      p["coupling"]["two_way"].get<bool>() ? "two-way" : "one-way", e["particles"].get<long>(),
      e["wall_s_per_simulated_second"].get<double>(), e["wall_s"].get<double>(), e["duration"].get<double>());
}

}  // namespace wavebroker::server
