#include "sph_client/case/case_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/format.hpp"
#include "common/input_error.hpp"
#include "common/json_fields.hpp"
#include "sph_client/case/case_keys.hpp"
#include "sph_client/case/case_physics.hpp"
#include "sph_client/case/case_sections.hpp"

namespace wavebroker::sph {

CaseSpec read_case(const nlohmann::json& j, const std::string& where, const std::string& base_dir) {
  const JsonFields f(j, where);
  f.only({"name", "description", "dimension", "dp", "preset", "smoothing", "physics", "time",
          "geometry", "domain", "gauges", "output", "stop_on_lost", "coupling", "bodies",
          "damping"});
  CaseSpec c;
  c.name = f.string_or("name", "case");
  if (f.has("dimension") && f.number("dimension") != 2.0) {
    f.fail("dimension", "only 2-D case files are supported so far (expected 2)");
  }
  c.geometry.dp = positive(f, "dp");
  c.stop_on_lost = boolean_or(f, "stop_on_lost", false);
  const double fluid_height = sections::read_geometry(f, c);  // h_swl defaults to it

  // Physics, smoothing and time (case_physics.hpp).
  const PhysicsPreset& preset = physics_preset(f);
  c.preset = preset.name;
  const PhysicsInfo info = read_physics(f, preset, {c.geometry.dp, fluid_height}, c.solver);
  c.h_over_dp = info.h_over_dp;
  c.h_swl = info.h_swl;
  c.expected_velocity = info.expected_velocity;
  c.t_end = info.t_end;
  c.warnings.insert(c.warnings.end(), info.warnings.begin(), info.warnings.end());
  c.geometry.g = -c.solver.interaction.gravity[1];
  c.geometry.eos = c.solver.interaction.eos;

  sections::read_domain(f, c);
  sections::read_bodies(f, base_dir, c);
  sections::read_damping(f, c);
  sections::read_gauges(f, c);
  sections::read_coupling(f, c);
  sections::read_output(f, c);
  sections::check_fluid_regions(c.geometry);
  return c;
}

CaseSpec load_case(const std::string& path) {
  return read_case(load_case_json(path), "case", std::filesystem::path(path).parent_path().string());
}

nlohmann::json load_case_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the case file");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {  // parse_error, out_of_range (1e400), ...
    throw InputError(path + ": not valid JSON: " + e.what());
  }
  return j;
}

void finish_case(CaseSpec& spec, const Geometry2& geometry) {
  auto& s = spec.solver;
  if (!spec.domain_given) {
    const double margin = 2.0 * s.interaction.h;
    double z_fluid_lo = std::numeric_limits<double>::infinity(), z_fluid_hi = -z_fluid_lo;
    for (std::size_t i = 0; i < geometry.fluid_count; ++i) {
      z_fluid_lo = std::min(z_fluid_lo, geometry.particles.pos[i][1]);
      z_fluid_hi = std::max(z_fluid_hi, geometry.particles.pos[i][1]);
    }
    s.domain_lower = geometry.lower - Vec<2>::Constant(margin);
    s.domain_upper = geometry.upper + Vec<2>(margin, margin + (z_fluid_hi - z_fluid_lo));
    return;
  }
  for (std::size_t i = 0; i < geometry.particles.size(); ++i) {
    const Vec<2>& x = geometry.particles.pos[i];
    if (!((x.array() >= s.domain_lower.array()).all() && (x.array() <= s.domain_upper.array()).all())) {
      throw InputError("case.domain: particle at (" + number_text(x[0]) + ", " +
                       number_text(x[1]) + ") lies outside the domain box");
    }
  }
}

}  // namespace wavebroker::sph
