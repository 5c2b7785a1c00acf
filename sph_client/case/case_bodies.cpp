#include <cmath>
#include <filesystem>
#include <memory>
#include <set>
#include <string>

#include "common/input_error.hpp"
#include "sph_client/case/case_keys.hpp"
#include "sph_client/case/case_sections.hpp"
#include "wave_theory/piston_wavemaker.hpp"
#include "wave_theory/time_series.hpp"

namespace wavebroker::sph::sections {

namespace {

constexpr std::size_t kMaxBodies = 10000;

// One entry of "bodies": its shape (box or polygon, read by read_shape) and its mass properties.
// A body's "motion": a piston paddle driven by a regular wave's signal or a measured file.
std::shared_ptr<const waves::PistonSignal> read_motion(const JsonFields& body,
                                                       const std::string& base_dir) {
  const JsonFields f(body.object("motion"), body.path("motion"));
  const std::string kind = f.string("kind");
  if (kind == "piston") {
    f.only({"kind", "H", "T", "depth", "order", "ramp_periods"});
    waves::RegularPistonSpec p;
    p.H = positive(f, "H");
    p.T = positive(f, "T");
    p.depth = positive(f, "depth");
    const double order = f.number_or("order", 2.0);
    if (order != 1.0 && order != 2.0) f.fail("order", "expected 1 or 2");
    p.order = static_cast<int>(order);
    p.ramp_periods = f.number_or("ramp_periods", 2.0);
    if (!(p.ramp_periods >= 0.0) || !std::isfinite(p.ramp_periods)) {
      f.fail("ramp_periods", "expected a number >= 0");
    }
    return std::make_shared<const waves::PistonSignal>(waves::PistonSignal::regular(p));
  }
  if (kind == "piston_file") {
    f.only({"kind", "file", "time_column", "x_column", "scale", "time_offset"});
    std::filesystem::path file = f.string("file");
    if (file.is_relative() && !base_dir.empty()) file = std::filesystem::path(base_dir) / file;
    waves::SeriesColumns cols;
    const auto column = [&](const char* key, std::size_t fallback) -> waves::ColumnRef {
      if (!f.has(key)) return fallback;
      const auto& v = f.any(key);
      if (v.is_string()) return v.get<std::string>();
      return static_cast<std::size_t>(f.unsigned_integer(key));
    };
    cols.time = column("time_column", 0);
    cols.value = column("x_column", 1);
    cols.scale = f.number_or("scale", 1.0);
    cols.time_offset = f.number_or("time_offset", 0.0);
    if (!std::isfinite(cols.scale) || cols.scale == 0.0) f.fail("scale", "expected a non-zero number");
    if (!std::isfinite(cols.time_offset)) f.fail("time_offset", "expected a finite number [s]");
    waves::require_regular_file(file.string());
    return std::make_shared<const waves::PistonSignal>(
        waves::PistonSignal::from_series(waves::read_text_series(file.string(), cols)));
  }
  f.fail("kind", "unknown motion \"" + kind + "\" (expected piston or piston_file)");
}

BodyCase read_body(const nlohmann::json& j, const std::string& where, Shape2& shape,
                   const std::string& base_dir) {
  const JsonFields f(j, where);
  f.only({"name", "shape", "lower", "upper", "points", "mass", "density", "relative_density",
          "centre_of_mass", "inertia", "fixed", "velocity", "omega", "motion", "damping"});
  nlohmann::json shape_keys = nlohmann::json::object();
  for (const char* k : {"shape", "lower", "upper", "points"}) {
    if (j.contains(k)) shape_keys[k] = j[k];
  }
  shape = read_shape(shape_keys, where, false);
  if (shape.kind != Shape2::Kind::box && shape.kind != Shape2::Kind::polygon) {
    f.fail("shape", "a body is a box or a polygon");
  }
  BodyCase b;
  b.where = where;
  b.name = f.string_or("name", "body");
  if (b.name.empty() || b.name.find_first_of(",\"\n\r/") != std::string::npos) {
    f.fail("name", "expected a non-empty name without commas, quotes, slashes or line breaks");
  }
  const int given = int(f.has("mass")) + int(f.has("density")) + int(f.has("relative_density"));
  if (f.has("motion")) {
    for (const char* k : {"mass", "density", "relative_density", "centre_of_mass", "inertia", "fixed",
                          "velocity", "omega", "damping"}) {
      if (f.has(k)) f.fail(k, "a body with a prescribed motion takes no mass properties or initial velocity");
    }
    b.motion = read_motion(f, base_dir);
    return b;
  }
  if (given != 1) f.fail("mass", "give exactly one of mass [kg/m], density [kg/m^3], relative_density");
  if (f.has("mass")) {
    b.mass_from = BodyCase::MassFrom::mass;
    b.mass_value = positive(f, "mass");
  } else if (f.has("density")) {
    b.mass_from = BodyCase::MassFrom::density;
    b.mass_value = positive(f, "density");
  } else {
    b.mass_from = BodyCase::MassFrom::relative_density;
    b.mass_value = positive(f, "relative_density");
  }
  if (f.has("centre_of_mass")) {
    b.centre_given = true;
    b.centre = vec2(f, "centre_of_mass");
  }
  if (f.has("inertia")) {
    b.inertia_given = true;
    b.inertia = positive(f, "inertia");
  }
  if (f.has("fixed")) {
    const auto& arr = f.any("fixed");
    if (!arr.is_array()) f.fail("fixed", "expected an array of \"x\", \"z\", \"theta\"");
    for (const auto& v : arr) {
      const std::string d = v.is_string() ? v.get<std::string>() : "";
      if (d == "x") {
        b.fixed[0] = true;
      } else if (d == "z") {
        b.fixed[1] = true;
      } else if (d == "theta") {
        b.fixed[2] = true;
      } else {
        f.fail("fixed", "unknown degree of freedom " + v.dump() + " (expected \"x\", \"z\", \"theta\")");
      }
    }
  }
  if (f.has("velocity")) b.velocity = vec2(f, "velocity");
  if (f.has("damping")) {  // linear dampers (a power take-off): {"x", "z" [N s/m per m], "theta" [N m s per m]}
    const JsonFields dmp(f.object("damping"), f.path("damping"));
    dmp.only({"x", "z", "theta"});
    for (int k = 0; k < 3; ++k) {
      const char* key = k == 0 ? "x" : (k == 1 ? "z" : "theta");
      b.damping[k] = dmp.number_or(key, 0.0);
      if (!(b.damping[k] >= 0.0) || !std::isfinite(b.damping[k])) dmp.fail(key, "expected a number >= 0");
    }
  }
  b.omega = f.number_or("omega", 0.0);
  if (!std::isfinite(b.omega)) f.fail("omega", "expected a finite number [rad/s]");
  return b;
}

}  // namespace

void read_bodies(const JsonFields& f, const std::string& base_dir, CaseSpec& c) {
  if (!f.has("bodies")) return;
  const auto& arr = f.any("bodies");
  if (!arr.is_array() || arr.size() > kMaxBodies) f.fail("bodies", "expected an array of bodies");
  std::set<std::string> names;
  for (std::size_t k = 0; k < arr.size(); ++k) {
    const std::string where = f.path("bodies") + "[" + std::to_string(k) + "]";
    Shape2 shape;
    c.bodies.push_back(read_body(arr[k], where, shape, base_dir));
    c.geometry.bodies.push_back(shape);
    if (!names.insert(c.bodies.back().name).second) {
      throw InputError(where + ".name: \"" + c.bodies.back().name + "\" is used twice");
    }
  }
}

}  // namespace wavebroker::sph::sections
