#include "sph_client/case/case_file.hpp"

#include <cmath>
#include <filesystem>
#include <memory>
#include <fstream>
#include <set>
#include <sstream>

#include "common/input_error.hpp"
#include "common/json_fields.hpp"
#include "common/number_text.hpp"
#include "sph_client/case/case_keys.hpp"
#include "sph_client/case/case_physics.hpp"
#include "protocol/codec.hpp"
#include "wave_theory/piston_wavemaker.hpp"
#include "wave_theory/time_series.hpp"

namespace wavebroker::sph {

namespace {

constexpr std::size_t kMaxShapes = 10000, kMaxPoints = 100000, kMaxGauges = 1000;

Shape2 read_shape(const nlohmann::json& j, const std::string& where, bool fluid) {
  const JsonFields f(j, where);
  Shape2 s;
  s.where = where;
  const std::string kind = f.string("shape");
  if (kind == "box") {
    s.kind = Shape2::Kind::box;
    fluid ? f.only({"shape", "lower", "upper", "velocity"}) : f.only({"shape", "lower", "upper"});
    s.lower = vec2(f, "lower");
    s.upper = vec2(f, "upper");
  } else if (kind == "polygon") {
    s.kind = Shape2::Kind::polygon;
    fluid ? f.only({"shape", "points", "velocity"}) : f.only({"shape", "points"});
    s.points = points(f, "points", kMaxPoints);
  } else if (!fluid && kind == "tank") {
    s.kind = Shape2::Kind::tank;
    f.only({"shape", "lower", "upper", "layers"});
    s.lower = vec2(f, "lower");
    s.upper = vec2(f, "upper");
  } else if (!fluid && kind == "line") {
    s.kind = Shape2::Kind::line;
    f.only({"shape", "points", "layers", "side"});
    s.points = points(f, "points", kMaxPoints);
    s.left_side = choice<bool>(f, "side", false, {{"right", false}, {"left", true}});
  } else {
    f.fail("shape", "unknown shape \"" + kind + "\" (expected " +
                        (fluid ? "box or polygon" : "tank, box, polygon or line") + ")");
  }
  if (f.has("layers")) {
    const double L = f.number("layers");
    if (!(L >= 1.0 && L <= 64.0 && L == std::floor(L))) f.fail("layers", "expected an integer 1-64");
    s.layers = static_cast<int>(L);
  }
  if (fluid && f.has("velocity")) s.velocity = vec2(f, "velocity");
  return s;
}

std::vector<Shape2> read_shapes(const JsonFields& f, const char* key, bool fluid) {
  std::vector<Shape2> out;
  if (!f.has(key)) return out;
  const auto& arr = f.any(key);
  if (!arr.is_array() || arr.size() > kMaxShapes) f.fail(key, "expected an array of shapes");
  for (std::size_t k = 0; k < arr.size(); ++k) {
    out.push_back(read_shape(arr[k], f.path(key) + "[" + std::to_string(k) + "]", fluid));
  }
  return out;
}

GaugeSpec read_gauge(const nlohmann::json& j, const std::string& where) {
  const JsonFields f(j, where);
  GaugeSpec g;
  g.name = f.string("name");
  if (g.name.empty() || g.name.find_first_of(",\"\n\r") != std::string::npos) {
    f.fail("name", "expected a non-empty name without commas, quotes or line breaks");
  }
  const std::string type = f.string("type");
  if (type == "elevation") {
    g.kind = GaugeSpec::Kind::elevation;
    f.only({"name", "type", "x"});
    g.at = Vec<2>(f.number("x"), 0.0);
    if (!std::isfinite(g.at[0])) f.fail("x", "expected a finite number");
  } else if (type == "pressure" || type == "velocity") {
    g.kind = type == "pressure" ? GaugeSpec::Kind::pressure : GaugeSpec::Kind::velocity;
    f.only({"name", "type", "at"});
    g.at = vec2(f, "at");
  } else if (type == "front") {
    g.kind = GaugeSpec::Kind::front;
    f.only({"name", "type", "z_max"});
    if (f.has("z_max")) g.z_max = f.number("z_max");
    if (std::isnan(g.z_max)) f.fail("z_max", "expected a number");
  } else {
    f.fail("type", "unknown gauge type \"" + type + "\" (expected elevation, pressure, velocity or front)");
  }
  return g;
}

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
  const double dp = positive(f, "dp");
  if (f.has("stop_on_lost")) {
    if (!f.any("stop_on_lost").is_boolean()) f.fail("stop_on_lost", "expected true or false");
    c.stop_on_lost = f.any("stop_on_lost").get<bool>();
  }

  // Geometry (read before physics: h_swl defaults to the fluid regions' height).
  const JsonFields g(f.object("geometry"), f.path("geometry"));
  g.only({"origin", "fluid", "walls"});
  c.geometry.dp = dp;
  if (g.has("origin")) c.geometry.origin = vec2(g, "origin");
  c.geometry.fluid = read_shapes(g, "fluid", true);
  c.geometry.walls = read_shapes(g, "walls", false);
  if (c.geometry.fluid.empty()) g.fail("fluid", "expected at least one fluid region");
  double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
  for (const auto& s : c.geometry.fluid) {
    if (s.kind == Shape2::Kind::box && !(s.upper[1] > s.lower[1] && s.upper[0] > s.lower[0])) {
      throw InputError(s.where + ".upper: expected upper > lower along x and z");
    }
    if (s.kind == Shape2::Kind::box) {
      z_lo = std::min(z_lo, s.lower[1]);
      z_hi = std::max(z_hi, s.upper[1]);
    }
    for (const auto& p : s.points) {
      z_lo = std::min(z_lo, p[1]);
      z_hi = std::max(z_hi, p[1]);
    }
  }

  // Physics, smoothing and time (case_physics.hpp).
  const PhysicsPreset& preset = physics_preset(f);
  c.preset = preset.name;
  const PhysicsInfo info = read_physics(f, preset, {dp, z_hi - z_lo}, c.solver);
  c.h_over_dp = info.h_over_dp;
  c.h_swl = info.h_swl;
  c.expected_velocity = info.expected_velocity;
  c.t_end = info.t_end;
  c.warnings.insert(c.warnings.end(), info.warnings.begin(), info.warnings.end());
  c.geometry.g = -c.solver.interaction.gravity[1];
  c.geometry.eos = c.solver.interaction.eos;

  if (f.has("domain")) {
    const JsonFields d(f.object("domain"), f.path("domain"));
    d.only({"lower", "upper"});
    c.solver.domain_lower = vec2(d, "lower");
    c.solver.domain_upper = vec2(d, "upper");
    if (!(c.solver.domain_upper.array() > c.solver.domain_lower.array()).all()) {
      d.fail("upper", "expected upper > lower along x and z");
    }
    c.domain_given = true;
  }

  if (f.has("bodies")) {
    const auto& arr = f.any("bodies");
    if (!arr.is_array() || arr.size() > kMaxShapes) f.fail("bodies", "expected an array of bodies");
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

  if (f.has("damping")) {
    const auto& arr = f.any("damping");
    if (!arr.is_array() || arr.size() > kMaxShapes) f.fail("damping", "expected an array of zones");
    for (std::size_t k = 0; k < arr.size(); ++k) {
      const JsonFields z(arr[k], f.path("damping") + "[" + std::to_string(k) + "]");
      z.only({"x_begin", "x_end", "beta"});
      DampingZone d;
      d.x_begin = z.number("x_begin");
      d.x_end = z.number("x_end");
      d.beta = z.number_or("beta", 10.0);
      if (!std::isfinite(d.x_begin) || !std::isfinite(d.x_end) || d.x_begin == d.x_end) {
        z.fail("x_end", "expected finite x_begin != x_end [m]");
      }
      if (!(d.beta > 0.0) || !std::isfinite(d.beta)) z.fail("beta", "expected a positive number [1/s]");
      c.solver.damping.push_back(d);
    }
  }

  if (f.has("gauges")) {
    const auto& arr = f.any("gauges");
    if (!arr.is_array() || arr.size() > kMaxGauges) f.fail("gauges", "expected an array of gauges");
    std::set<std::string> columns{"t"};  // every gauges.csv column must be unique
    for (std::size_t k = 0; k < arr.size(); ++k) {
      c.gauges.push_back(read_gauge(arr[k], f.path("gauges") + "[" + std::to_string(k) + "]"));
      const GaugeSpec& g = c.gauges.back();
      std::vector<std::string> mine{g.name};
      if (g.kind == GaugeSpec::Kind::velocity) mine = {g.name + "_u", g.name + "_w"};
      for (const auto& col : mine) {
        if (!columns.insert(col).second) {
          throw InputError(f.path("gauges") + "[" + std::to_string(k) + "].name: \"" + g.name +
                           "\" gives the column \"" + col + "\", which is used twice");
        }
      }
    }
  }

  if (f.has("coupling")) {
    const JsonFields k(f.object("coupling"), f.path("coupling"));
    k.only({"depth", "z_bed", "inlet_x", "outlet_x", "layers", "gauge_offset",
            "dt", "gauges_x", "source", "absorption", "two_way"});
    auto& cp = c.coupling;
    cp.enabled = true;
    cp.depth = positive(k, "depth");
    cp.z_bed = k.number_or("z_bed", 0.0);
    cp.inlet_x = k.number("inlet_x");
    cp.outlet_x = k.number("outlet_x");
    if (!std::isfinite(cp.z_bed) || !std::isfinite(cp.inlet_x) || !(cp.outlet_x > cp.inlet_x)) {
      k.fail("outlet_x", "expected finite inlet_x < outlet_x and z_bed");
    }
    if (k.has("layers")) {
      const double L = k.number("layers");
      if (!(L >= 1.0 && L <= 64.0 && L == std::floor(L))) k.fail("layers", "expected an integer 1-64");
      cp.layers = static_cast<int>(L);
    }
    // WG_in / WG_out distance from the thresholds [m]: max(8 dp, 0.4 d) by default, what the
    // planner validated (docs/decisions.md); a distance in metres stays when --case-dp changes dp.
    const double offset = positive_or(k, "gauge_offset", std::max(8.0 * dp, 0.4 * cp.depth));
    cp.gauge_offset = offset;
    if (!(2.0 * offset < cp.outlet_x - cp.inlet_x)) {
      k.fail("gauge_offset",
             "expected WG_in and WG_out inside the fluid: twice the offset under outlet_x - inlet_x");
    }
    cp.dt = positive(k, "dt");
    cp.gauges_x = k.numbers_or_empty("gauges_x", 1000);
    for (double x : cp.gauges_x) {
      if (!(x > cp.inlet_x && x < cp.outlet_x)) {
        k.fail("gauges_x", "expected positions between inlet_x and outlet_x (in the fluid)");
      }
    }
    if (k.has("source")) {
      cp.source = k.any("source");
      if (!cp.source.is_object()) k.fail("source", "expected a wave-source spec object");
    }
    if (k.has("absorption")) {
      const auto& a = k.any("absorption");
      if (!a.is_boolean()) k.fail("absorption", "expected true or false (eqs. 15-16 at WG_in and WG_out)");
      cp.absorption = a.get<bool>();
    }
    if (k.has("two_way")) {
      const JsonFields t(k.object("two_way"), k.path("two_way"));
      t.only({"spacing", "x_begin", "x_end", "relax_width", "mask"});
      TwoWayCase w;
      w.spacing = positive_or(t, "spacing", 0.0);
      // A gauge closer to a threshold than 2 h (4 dp) misses fluid in its kernel and reads low
      // (-0.24 m at the inlet threshold itself in a run): by default the stretch between WG_in
      // and WG_out.
      const double dp = c.geometry.dp, inside = cp.gauge_offset;
      w.x_begin = t.number_or("x_begin", cp.inlet_x + inside);
      w.x_end = t.number_or("x_end", cp.outlet_x - inside);
      if (!(w.x_begin >= cp.inlet_x + 4.0 * dp - 1e-9 && w.x_end <= cp.outlet_x - 4.0 * dp + 1e-9 &&
            w.x_end > w.x_begin)) {
        t.fail("x_end", "expected inlet_x + 4 dp <= x_begin < x_end <= outlet_x - 4 dp (closer to a "
                        "threshold the gauge's kernel reaches into the buffer and reads low)");
      }
      w.settings.relax_width = positive(t, "relax_width");
      if (2.0 * w.settings.relax_width > w.x_end - w.x_begin) {
        t.fail("relax_width", "expected at most half of x_end - x_begin");
      }
      if (t.has("mask")) {
        const std::vector<double> m = t.numbers("mask", 2);
        if (m.size() != 2 || !(m[1] > m[0]) || !std::isfinite(m[0] + m[1])) {
          t.fail("mask", "expected [x_begin, x_end] with x_begin < x_end [m]");
        }
        w.settings.mask_begin = m[0];
        w.settings.mask_end = m[1];
      }
      cp.two_way = w;
    }
  }

  if (f.has("output")) {
    const JsonFields o(f.object("output"), f.path("output"));
    o.only({"vtk_every", "gauges_every", "diagnostics_every", "progress_every"});
    c.output.vtk_every = non_negative_or(o, "vtk_every", 0.0);
    c.output.gauges_every = non_negative_or(o, "gauges_every", 0.0);
    c.output.diagnostics_every = non_negative_or(o, "diagnostics_every", 0.0);
    c.output.progress_every = non_negative_or(o, "progress_every", 2.0);
  }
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
      throw InputError("case.domain: particle at (" + std::to_string(x[0]) + ", " +
                       std::to_string(x[1]) + ") lies outside the domain box");
    }
  }
}

}  // namespace wavebroker::sph
