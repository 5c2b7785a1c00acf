#include "sph_client/case/case_physics.hpp"

#include <cmath>
#include <limits>

#include "common/input_error.hpp"
#include "common/format.hpp"
#include "sph_client/case/case_keys.hpp"
#include "sph_client/sph/tait_eos.hpp"

namespace wavebroker::sph {

namespace {

using Scheme = SolverConfig<2>::Scheme;

constexpr PhysicsPreset kPresets[] = {
    {"default", 2.0, 0.005, 0.0, 0.1, DeltaSph::Form::fourtakas, 2.0, Scheme::symplectic},
    {"paper", 2.0, 0.01, 1.0, 0.1, DeltaSph::Form::molteni_colagrossi, 0.0, Scheme::verlet},
};

// Smoothing length h [m]: exactly one of h [m], h_over_dp, coefh (DualSPHysics 2-D:
// h = coefh sqrt(2) dp), else the preset's h/dp.
double read_smoothing(const JsonFields& root, const PhysicsPreset& preset, double dp) {
  double h = preset.h_over_dp * dp;
  if (root.has("smoothing")) {
    const JsonFields s(root.object("smoothing"), root.path("smoothing"));
    s.only({"h", "h_over_dp", "coefh"});
    const int given = int(s.has("h")) + int(s.has("h_over_dp")) + int(s.has("coefh"));
    if (given != 1) s.fail("h", "give exactly one of h [m], h_over_dp, coefh");
    if (s.has("h")) h = positive(s, "h");
    if (s.has("h_over_dp")) h = positive(s, "h_over_dp") * dp;
    if (s.has("coefh")) h = positive(s, "coefh") * std::sqrt(2.0) * dp;
  }
  if (!(h / dp >= 1.0 && h / dp <= 4.0)) {
    root.fail("smoothing", "h/dp = " + number_text(h / dp) + " is outside 1-4");
  }
  return h;
}

void read_time(const JsonFields& root, const PhysicsPreset& preset, SolverConfig<2>& s,
               PhysicsInfo& info) {
  const JsonFields t(root.object("time"), root.path("time"));
  t.only({"t_end", "scheme", "cfl", "verlet_euler_every", "dt_min", "dt_max"});
  info.t_end = positive(t, "t_end");
  s.scheme = choice<Scheme>(t, "scheme", preset.scheme,
                            {{"symplectic", Scheme::symplectic}, {"verlet", Scheme::verlet}});
  s.time_step.cfl = positive_or(t, "cfl", 0.2);
  s.time_step.dt_min = non_negative_or(t, "dt_min", 0.0);
  s.time_step.dt_max = positive_or(t, "dt_max", std::numeric_limits<double>::infinity());
  s.verlet_euler_every = integer_or(t, "verlet_euler_every", 1, 1000000, s.verlet_euler_every);
  if (!(s.time_step.cfl <= 1.0)) t.fail("cfl", "expected a CFL number in (0, 1]");
  if (!std::isfinite(s.time_step.dt_min)) t.fail("dt_min", "expected a finite floor on dt [s]");
  if (s.time_step.dt_min > s.time_step.dt_max) t.fail("dt_min", "expected dt_min <= dt_max");
  s.time_step.validate();  // the checks above are all it makes
}

}  // namespace

nlohmann::json resolved_physics(const SolverConfig<2>& s) {
  const auto& prm = s.interaction;
  const bool fourtakas = prm.delta_sph.form == DeltaSph::Form::fourtakas;
  return {{"h", prm.h},
          {"physics",
           {{"rho0", prm.eos.rho0}, {"gamma", prm.eos.gamma}, {"g", -prm.gravity[1]},
            {"c0", prm.eos.c0}, {"viscosity_alpha", prm.viscosity.alpha},
            {"visco_bound_factor", prm.visco_bound_factor}, {"delta_sph", prm.delta_sph.delta},
            {"delta_sph_form", fourtakas ? "fourtakas" : "molteni_colagrossi"},
            {"shifting", s.shifting.coefficient},
            {"max_density_deviation", s.max_density_deviation}}},
          {"time",
           {{"scheme", s.scheme == Scheme::verlet ? "verlet" : "symplectic"},
            {"cfl", s.time_step.cfl}, {"dt_min", s.time_step.dt_min},
            {"dt_max", std::isfinite(s.time_step.dt_max) ? nlohmann::json(s.time_step.dt_max)
                                                         : nlohmann::json("none")},
            {"verlet_euler_every", s.verlet_euler_every}}}};
}

const PhysicsPreset& physics_preset(const JsonFields& root) {
  const std::string name = root.string_or("preset", "default");
  for (const PhysicsPreset& p : kPresets) {
    if (name == p.name) return p;
  }
  root.fail("preset", "unknown preset \"" + name + "\" (expected default or paper)");
}

PhysicsInfo read_physics(const JsonFields& root, const PhysicsPreset& preset,
                         const PhysicsInput& in, SolverConfig<2>& s) {
  PhysicsInfo info;
  auto& prm = s.interaction;
  prm.h = read_smoothing(root, preset, in.dp);
  info.h_over_dp = prm.h / in.dp;

  const nlohmann::json empty = nlohmann::json::object();
  const JsonFields p(root.has("physics") ? root.object("physics") : empty, root.path("physics"));
  p.only({"rho0", "gamma", "g", "c0", "coefsound", "h_swl", "expected_velocity",
          "viscosity_alpha", "visco_bound_factor", "delta_sph", "delta_sph_form",
          "max_density_deviation", "shifting"});
  prm.eos.rho0 = positive_or(p, "rho0", 1000.0);
  prm.eos.gamma = positive_or(p, "gamma", 7.0);
  const double g = positive_or(p, "g", 9.81);
  if (p.has("c0") && p.has("coefsound")) p.fail("c0", "give c0 or coefsound, not both");
  if (!p.has("h_swl") && !(in.fluid_height > 0.0 && std::isfinite(in.fluid_height))) {
    root.fail("geometry", "the fluid regions have no height (needed for c0 unless physics.h_swl is given)");
  }
  info.h_swl = positive_or(p, "h_swl", in.fluid_height);
  info.expected_velocity = positive_or(p, "expected_velocity", std::sqrt(2.0 * g * info.h_swl));
  prm.eos.c0 = p.has("c0") ? positive(p, "c0")
                           : speed_of_sound(positive_or(p, "coefsound", 20.0), g, info.h_swl);
  prm.viscosity.alpha = non_negative_or(p, "viscosity_alpha", preset.viscosity_alpha);
  prm.visco_bound_factor = non_negative_or(p, "visco_bound_factor", preset.visco_bound_factor);
  prm.delta_sph.delta = non_negative_or(p, "delta_sph", preset.delta_sph);
  prm.delta_sph.form = choice<DeltaSph::Form>(
      p, "delta_sph_form", preset.delta_sph_form,
      {{"molteni_colagrossi", DeltaSph::Form::molteni_colagrossi},
       {"fourtakas", DeltaSph::Form::fourtakas}});
  prm.gravity = Vec<2>(0.0, -g);
  s.max_density_deviation = positive_or(p, "max_density_deviation", 0.5);
  s.shifting.coefficient = non_negative_or(p, "shifting", preset.shifting);
  if (prm.eos.c0 < 10.0 * info.expected_velocity) {
    info.warnings.push_back("c0 = " + number_text(prm.eos.c0) +
                            " m/s is under 10x the largest expected velocity " +
                            number_text(info.expected_velocity) +
                            " m/s: density will vary by more than 1 %");
  }
  read_time(root, preset, s, info);
  return info;
}

}  // namespace wavebroker::sph
