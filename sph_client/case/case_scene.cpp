#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "common/format.hpp"
#include "common/input_error.hpp"
#include "sph_client/case/case_keys.hpp"
#include "sph_client/case/case_sections.hpp"

namespace wavebroker::sph::sections {

namespace {

constexpr std::size_t kMaxShapes = 10000, kMaxPoints = 100000, kMaxGauges = 1000;

// The box around a fluid region [m].
void extent(const Shape2& s, Vec<2>& lo, Vec<2>& hi) {
  lo = s.lower;
  hi = s.upper;
  if (s.kind != Shape2::Kind::polygon) return;  // read_shape: at least 3 points
  lo = hi = s.points.front();
  for (const auto& p : s.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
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

}  // namespace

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
    if (s.points.size() < 3) f.fail("points", "expected at least 3 points [[x, z], ...]");
  } else if (!fluid && kind == "tank") {
    s.kind = Shape2::Kind::tank;
    f.only({"shape", "lower", "upper", "layers"});
    s.lower = vec2(f, "lower");
    s.upper = vec2(f, "upper");
  } else if (!fluid && kind == "line") {
    s.kind = Shape2::Kind::line;
    f.only({"shape", "points", "layers", "side"});
    s.points = points(f, "points", kMaxPoints);
    if (s.points.size() < 2) f.fail("points", "expected at least 2 points [[x, z], ...]");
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

static std::vector<Shape2> read_shapes(const JsonFields& f, const char* key, bool fluid) {
  std::vector<Shape2> out;
  if (!f.has(key)) return out;
  const auto& arr = f.any(key);
  if (!arr.is_array() || arr.size() > kMaxShapes) f.fail(key, "expected an array of shapes");
  for (std::size_t k = 0; k < arr.size(); ++k) {
    out.push_back(read_shape(arr[k], f.path(key) + "[" + std::to_string(k) + "]", fluid));
  }
  return out;
}

double read_geometry(const JsonFields& f, CaseSpec& c) {
  const JsonFields g(f.object("geometry"), f.path("geometry"));
  g.only({"origin", "fluid", "walls"});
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

  return z_hi - z_lo;
}

void check_fluid_regions(const GeometrySpec2& g) {
  for (const Shape2& s : g.fluid) {
    Vec<2> lo, hi;
    extent(s, lo, hi);
    const Vec<2> n = (hi - lo) / g.dp;
    if (n.minCoeff() < 2.0) {
      throw InputError(s.where + ": " + number_text(n[0]) + " x " + number_text(n[1]) +
                       " particles at dp = " + number_text(g.dp) +
                       " m: a fluid region must be at least 2 particles across (lower dp)");
    }
    bool in_a_tank = false, has_tank = false;
    for (const Shape2& w : g.walls) {
      if (w.kind != Shape2::Kind::tank) continue;
      has_tank = true;
      in_a_tank = in_a_tank || (lo[0] >= w.lower[0] - 1e-9 && hi[0] <= w.upper[0] + 1e-9 &&
                                lo[1] >= w.lower[1] - 1e-9);
    }
    if (has_tank && !in_a_tank) {
      throw InputError(s.where + ": the region [" + number_text(lo[0]) + ", " + number_text(hi[0]) +
                       "] x [" + number_text(lo[1]) + ", " + number_text(hi[1]) +
                       "] m is not inside any tank of geometry.walls: its fluid would fall out");
    }
  }
}

void read_damping(const JsonFields& f, CaseSpec& c) {
  if (!f.has("damping")) return;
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

void read_gauges(const JsonFields& f, CaseSpec& c) {
  if (!f.has("gauges")) return;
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

void read_domain(const JsonFields& f, CaseSpec& c) {
  if (!f.has("domain")) return;
  const JsonFields d(f.object("domain"), f.path("domain"));
  d.only({"lower", "upper"});
  c.solver.domain_lower = vec2(d, "lower");
  c.solver.domain_upper = vec2(d, "upper");
  if (!(c.solver.domain_upper.array() > c.solver.domain_lower.array()).all()) {
    d.fail("upper", "expected upper > lower along x and z");
  }
  c.domain_given = true;
}

void read_output(const JsonFields& f, CaseSpec& c) {
  if (!f.has("output")) return;
  const JsonFields o(f.object("output"), f.path("output"));
  o.only({"vtk_every", "gauges_every", "diagnostics_every", "progress_every"});
  c.output.vtk_every = non_negative_or(o, "vtk_every", 0.0);
  c.output.gauges_every = non_negative_or(o, "gauges_every", 0.0);
  c.output.diagnostics_every = non_negative_or(o, "diagnostics_every", 0.0);
  c.output.progress_every = non_negative_or(o, "progress_every", 2.0);
}

}  // namespace wavebroker::sph::sections
