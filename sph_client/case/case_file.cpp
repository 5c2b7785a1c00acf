#include "sph_client/case/case_file.hpp"

#include <cmath>
#include <filesystem>
#include <memory>
#include <fstream>
#include <set>
#include <sstream>

#include "common/input_error.hpp"
#include "common/json_fields.hpp"
#include "protocol/codec.hpp"
#include "wave_theory/piston_wavemaker.hpp"
#include "wave_theory/time_series.hpp"

namespace wavebroker::sph {

namespace {

constexpr std::size_t kMaxShapes = 10000, kMaxPoints = 100000, kMaxGauges = 1000;

double positive(const JsonFields& f, const char* key) {
  const double v = f.number(key);
  if (!(v > 0.0) || !std::isfinite(v)) f.fail(key, "expected a positive number");
  return v;
}

double positive_or(const JsonFields& f, const char* key, double fallback) {
  return f.has(key) ? positive(f, key) : fallback;
}

double non_negative_or(const JsonFields& f, const char* key, double fallback) {
  if (!f.has(key)) return fallback;
  const double v = f.number(key);
  if (!(v >= 0.0) || !std::isfinite(v)) f.fail(key, "expected a number >= 0");
  return v;
}

Vec<2> vec2(const JsonFields& f, const char* key) {
  const auto v = f.numbers(key, 2);
  if (v.size() != 2) f.fail(key, "expected [x, z]");
  const Vec<2> x(v[0], v[1]);
  if (!x.allFinite()) f.fail(key, "expected finite numbers");
  return x;
}

std::vector<Vec<2>> points(const JsonFields& f, const char* key) {
  const auto& arr = f.any(key);
  if (!arr.is_array() || arr.size() > kMaxPoints) f.fail(key, "expected an array of [x, z] points");
  std::vector<Vec<2>> out;
  for (std::size_t k = 0; k < arr.size(); ++k) {
    const auto& p = arr[k];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
      f.fail(key, "point " + std::to_string(k) + ": expected [x, z]");
    }
    out.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  return out;
}

template <class E>
E choice(const JsonFields& f, const char* key, E fallback,
         std::initializer_list<std::pair<const char*, E>> options) {
  if (!f.has(key)) return fallback;
  const std::string v = f.string(key);
  std::string names;
  for (const auto& [name, value] : options) {
    if (v == name) return value;
    names += names.empty() ? name : std::string(", ") + name;
  }
  f.fail(key, "unknown value \"" + v + "\" (expected one of " + names + ")");
}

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
    s.points = points(f, "points");
  } else if (!fluid && kind == "tank") {
    s.kind = Shape2::Kind::tank;
    f.only({"shape", "lower", "upper", "layers"});
    s.lower = vec2(f, "lower");
    s.upper = vec2(f, "upper");
  } else if (!fluid && kind == "line") {
    s.kind = Shape2::Kind::line;
    f.only({"shape", "points", "layers", "side"});
    s.points = points(f, "points");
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
  f.only({"name", "dimension", "dp", "smoothing", "physics", "time", "geometry", "domain",
          "gauges", "output", "stop_on_lost", "description", "coupling", "bodies", "damping"});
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

  // Smoothing length: exactly one of h [m], h_over_dp, coefh (DualSPHysics: h = coefh sqrt(2) dp).
  double h = 2.0 * dp;
  if (f.has("smoothing")) {
    const JsonFields s(f.object("smoothing"), f.path("smoothing"));
    s.only({"h", "h_over_dp", "coefh"});
    const int given = int(s.has("h")) + int(s.has("h_over_dp")) + int(s.has("coefh"));
    if (given != 1) s.fail("h", "give exactly one of h [m], h_over_dp, coefh");
    if (s.has("h")) h = positive(s, "h");
    if (s.has("h_over_dp")) h = positive(s, "h_over_dp") * dp;
    if (s.has("coefh")) h = positive(s, "coefh") * std::sqrt(2.0) * dp;
  }
  c.h_over_dp = h / dp;
  if (c.h_over_dp < 1.0 || c.h_over_dp > 4.0) {
    f.fail("smoothing", "h/dp = " + std::to_string(c.h_over_dp) + " is outside 1-4");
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

  // Physics.
  auto& prm = c.solver.interaction;
  prm.h = h;
  double gravity = 9.81;
  double c0 = 0.0, coefsound = 20.0;
  {
    const nlohmann::json empty = nlohmann::json::object();
    const JsonFields p(f.has("physics") ? f.object("physics") : empty, f.path("physics"));
    p.only({"rho0", "gamma", "g", "c0", "coefsound", "h_swl", "expected_velocity",
            "viscosity_alpha", "visco_bound_factor", "viscosity_sound_speed", "delta_sph",
            "delta_sph_form", "delta_sph_near_boundary", "wall_correction",
            "clamp_wall_density", "max_density_deviation", "shifting",
            "shifting_free_surface"});
    prm.eos.rho0 = positive_or(p, "rho0", 1000.0);
    prm.eos.gamma = positive_or(p, "gamma", 7.0);
    gravity = positive_or(p, "g", 9.81);
    if (p.has("c0") && p.has("coefsound")) p.fail("c0", "give c0 or coefsound, not both");
    c0 = p.has("c0") ? positive(p, "c0") : 0.0;
    coefsound = positive_or(p, "coefsound", 20.0);
    if (!p.has("h_swl") && !(z_hi > z_lo && std::isfinite(z_hi - z_lo))) {
      g.fail("fluid", "the fluid regions have no height (needed for c0 unless physics.h_swl is given)");
    }
    c.h_swl = positive_or(p, "h_swl", z_hi - z_lo);
    c.expected_velocity = positive_or(p, "expected_velocity", std::sqrt(2.0 * gravity * c.h_swl));
    prm.viscosity.alpha = non_negative_or(p, "viscosity_alpha", 0.01);
    prm.visco_bound_factor = non_negative_or(p, "visco_bound_factor", 1.0);
    using Speed = InteractionParams<2>::ViscositySoundSpeed;
    prm.visc_sound_speed = choice<Speed>(p, "viscosity_sound_speed", Speed::reference_c0,
                                         {{"c0", Speed::reference_c0}, {"pair_mean", Speed::pair_mean}});
    prm.delta_sph.delta = non_negative_or(p, "delta_sph", 0.1);
    prm.delta_sph.form = choice<DeltaSph::Form>(
        p, "delta_sph_form", DeltaSph::Form::molteni_colagrossi,
        {{"molteni_colagrossi", DeltaSph::Form::molteni_colagrossi},
         {"fourtakas", DeltaSph::Form::fourtakas}});
    prm.delta_sph.near_boundary = choice<DeltaSph::NearBoundary>(
        p, "delta_sph_near_boundary", DeltaSph::NearBoundary::off_for_particle,
        {{"off_for_particle", DeltaSph::NearBoundary::off_for_particle},
         {"skip_pairs", DeltaSph::NearBoundary::skip_pairs}});
    if (p.has("wall_correction")) {
      const auto& w = p.any("wall_correction");
      if (w.is_string() && w.get<std::string>() == "bodies") {
        c.solver.wall_correction.enabled = true;  // the walls' ghosts are dropped (case_run)
        c.wall_correction_bodies_only = true;
      } else if (w.is_boolean()) {
        c.solver.wall_correction.enabled = w.get<bool>();
      } else {
        p.fail("wall_correction", "expected true, false or \"bodies\"");
      }
    }
    if (p.has("clamp_wall_density")) {
      if (!p.any("clamp_wall_density").is_boolean()) p.fail("clamp_wall_density", "expected true or false");
      c.solver.clamp_wall_density = p.any("clamp_wall_density").get<bool>();
    }
    c.solver.max_density_deviation = positive_or(p, "max_density_deviation", 0.5);
    c.solver.shifting.coefficient = non_negative_or(p, "shifting", 0.0);
    c.solver.shifting.free_surface_threshold = non_negative_or(p, "shifting_free_surface", 0.0);
  }
  prm.gravity = Vec<2>(0.0, -gravity);
  prm.eos.c0 = c0 > 0.0 ? c0 : speed_of_sound(coefsound, gravity, c.h_swl);
  if (prm.eos.c0 < 10.0 * c.expected_velocity) {
    c.warnings.push_back("c0 = " + std::to_string(prm.eos.c0) + " m/s is under 10x the largest "
                         "expected velocity " + std::to_string(c.expected_velocity) +
                         " m/s: density will vary by more than 1 %");
  }
  c.geometry.g = gravity;
  c.geometry.eos = prm.eos;

  // Time.
  {
    const JsonFields t(f.object("time"), f.path("time"));
    t.only({"t_end", "scheme", "cfl", "verlet_euler_every", "dt_min", "dt_max"});
    c.t_end = positive(t, "t_end");
    using Scheme = SolverConfig<2>::Scheme;
    c.solver.scheme = choice<Scheme>(t, "scheme", Scheme::symplectic,
                                     {{"symplectic", Scheme::symplectic}, {"verlet", Scheme::verlet}});
    c.solver.time_step.cfl = positive_or(t, "cfl", 0.2);
    c.solver.time_step.dt_min = non_negative_or(t, "dt_min", 0.0);
    c.solver.time_step.dt_max = positive_or(t, "dt_max", std::numeric_limits<double>::infinity());
    if (t.has("verlet_euler_every")) {
      const double n = t.number("verlet_euler_every");
      if (!(n >= 1.0 && n <= 1e6 && n == std::floor(n))) t.fail("verlet_euler_every", "expected an integer >= 1");
      c.solver.verlet_euler_every = static_cast<int>(n);
    }
    try {
      c.solver.time_step.validate();
    } catch (const InputError& e) {
      t.fail("cfl", e.what());
    }
  }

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
    k.only({"depth", "z_bed", "inlet_x", "outlet_x", "layers", "gauge_offset_dp", "gauge_offset",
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
    // WG_in / WG_out: in dp (the paper's 8 dp), or in metres, which a --case-dp run keeps (the
    // flume's K_D at dp = 0.01 m: 0.92 with 8 dp = 0.08 m, 0.97 with 0.16 m; open_boundaries.md)
    if (k.has("gauge_offset") && k.has("gauge_offset_dp")) {
      k.fail("gauge_offset", "give gauge_offset [m] or gauge_offset_dp [dp], not both");
    }
    cp.gauge_offset_dp = k.has("gauge_offset") ? positive(k, "gauge_offset") / c.geometry.dp
                                               : positive_or(k, "gauge_offset_dp", 8.0);
    if (!(2.0 * cp.gauge_offset_dp * c.geometry.dp < cp.outlet_x - cp.inlet_x)) {
      k.fail(k.has("gauge_offset") ? "gauge_offset" : "gauge_offset_dp",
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
      const double dp = c.geometry.dp, inside = cp.gauge_offset_dp * dp;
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
