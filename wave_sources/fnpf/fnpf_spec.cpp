#include "wave_sources/fnpf/fnpf_spec.hpp"

#include <algorithm>
#include <cmath>

#include "common/format.hpp"
#include "wave_sources/fnpf/fnpf_source.hpp"
#include "wave_sources/source_factory.hpp"

namespace wavebroker::waves::fnpf {
namespace {

int integer_in(const JsonFields& f, const char* key, int fallback, int lo, int hi) {
  if (!f.has(key)) return fallback;
  const double v = f.number(key);
  if (!(v >= lo && v <= hi) || v != std::floor(v)) {
    f.fail(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<int>(v);
}

RelaxationZoneSpec read_zone(const JsonFields& parent, const char* key, bool generation,
                             double x0, double x1) {
  const JsonFields z(parent.object(key), parent.path(key));
  z.only({"x_begin", "x_end", "shape", "exponent"});
  RelaxationZoneSpec s;
  s.generation = generation;
  s.x_begin = z.number("x_begin");
  s.x_end = z.number("x_end");
  if (!(s.x_begin >= x0 - 1e-9 && s.x_end <= x1 + 1e-9 && s.x_end > s.x_begin)) {
    z.fail("x_end", "the zone must lie inside the flume [" + number_text(x0) + ", " +
                        number_text(x1) + "] m with x_begin < x_end");
  }
  s.outer_at_begin = (s.x_begin - x0) <= (x1 - s.x_end);
  const std::string shape = z.string_or("shape", "polynomial");
  if (shape == "polynomial") {
    s.shape = RelaxationShape::polynomial;
  } else if (shape == "exponential") {
    s.shape = RelaxationShape::exponential;
  } else {
    z.fail("shape", "must be \"polynomial\" or \"exponential\"");
  }
  s.exponent = z.number_or("exponent", 3.5);
  if (!(s.exponent >= 1.0 && s.exponent <= 20.0)) z.fail("exponent", "must be in [1, 20]");
  return s;
}

LaplaceSolverSettings read_solver(const JsonFields& parent) {
  LaplaceSolverSettings s;
  if (!parent.has("solver")) return s;
  const JsonFields f(parent.object("solver"), parent.path("solver"));
  f.only({"method", "tolerance", "restart", "max_iterations", "preconditioner_order",
          "preconditioner_lu"});
  const std::string method = f.string_or("method", "gmres");
  if (method == "gmres") {
    s.method = LaplaceMethod::gmres;
  } else if (method == "direct") {
    s.method = LaplaceMethod::direct;
  } else {
    f.fail("method", "must be \"gmres\" or \"direct\"");
  }
  s.tolerance = f.number_or("tolerance", s.tolerance);
  if (!(s.tolerance >= 1e-14 && s.tolerance <= 1e-2)) f.fail("tolerance", "must be in [1e-14, 1e-2]");
  s.restart = integer_in(f, "restart", s.restart, 2, 100);
  s.max_iterations = integer_in(f, "max_iterations", s.max_iterations, 1, 100000);
  const int order = integer_in(f, "preconditioner_order", 2, 2, 10);
  if (order % 2 != 0) f.fail("preconditioner_order", "must be even");
  s.preconditioner_width = order + 1;
  const std::string lu = f.string_or("preconditioner_lu", "block");
  if (lu != "block" && lu != "sparse") f.fail("preconditioner_lu", "must be \"block\" or \"sparse\"");
  s.block_lu = lu == "block";
  return s;
}

SmoothingSettings read_smoothing(const JsonFields& parent) {
  SmoothingSettings s;
  if (!parent.has("smoothing")) return s;
  const JsonFields f(parent.object("smoothing"), parent.path("smoothing"));
  f.only({"points", "order", "every"});
  s.points = integer_in(f, "points", 13, 3, 41);
  if (s.points % 2 == 0) f.fail("points", "must be odd");
  s.order = integer_in(f, "order", std::min(10, s.points - 1), 0, s.points - 1);
  s.every = integer_in(f, "every", 1, 1, 1000000);
  return s;
}

BreakingFilterSettings read_breaking(const JsonFields& parent) {
  BreakingFilterSettings s;
  if (!parent.has("breaking")) return s;
  const JsonFields f(parent.object("breaking"), parent.path("breaking"));
  f.only({"acceleration", "half_width"});
  s.beta = f.number_or("acceleration", 0.5);
  if (!(s.beta > 0.0 && s.beta <= 2.0)) f.fail("acceleration", "must be in (0, 2] (a fraction of g)");
  s.half_width = integer_in(f, "half_width", 5, 1, 100);
  return s;
}

// The sigma grid; returns the finite-difference order.
int read_grid(const JsonFields& f, SigmaGridSpec& grid) {
  grid.x0 = f.number_or("x0", 0.0);
  if (!(std::abs(grid.x0) <= 1e6)) f.fail("x0", "must be within +-1e6 m");
  grid.length = f.number("length");
  if (!(grid.length > 0.0 && grid.length < 1e5)) f.fail("length", "must be in (0, 1e5) m");
  const int order = integer_in(f, "order", 6, 2, 10);
  if (order % 2 != 0) f.fail("order", "must be even (centred stencils of order + 1 points)");
  grid.width = order + 1;
  if (f.has("dx") == f.has("nx")) f.fail("dx", "give exactly one of \"dx\" [m] and \"nx\" (columns)");
  if (f.has("dx")) {
    const double dx = f.number("dx");
    if (!(dx > 0.0)) f.fail("dx", "must be positive [m]");
    const double cells = grid.length / dx;
    if (!(cells <= 50000.0) || std::abs(cells - std::round(cells)) > 1e-6 * cells) {
      f.fail("dx", "must divide the length " + number_text(grid.length) + " m into at most 50000 cells");
    }
    grid.nx = static_cast<int>(std::round(cells)) + 1;
  } else {
    grid.nx = integer_in(f, "nx", 0, 2, 50001);
  }
  if (grid.nx < grid.width) {
    f.fail(f.has("dx") ? "dx" : "nx", "gives " + std::to_string(grid.nx) + " columns, fewer than the " +
                                          std::to_string(grid.width) + " of one stencil");
  }
  grid.nz = integer_in(f, "levels", 9, 3, 64);
  if (static_cast<double>(grid.nx) * grid.nz > 5e5) {
    f.fail("levels", "the grid has " + std::to_string(grid.nx * grid.nz) +
                         " nodes, more than the 500000 this 2-D model is meant for");
  }
  const std::string clustering = f.string_or("clustering", "sine");
  if (clustering != "sine" && clustering != "uniform") {
    f.fail("clustering", "must be \"sine\" (towards the surface) or \"uniform\"");
  }
  grid.clustered = clustering == "sine";
  return order;
}

void read_zones(const JsonFields& f, FnpfSettings& s) {
  const SigmaGridSpec& grid = s.grid;
  const double x1 = grid.x0 + grid.length;
  if (f.has("generation")) s.zones.push_back(read_zone(f, "generation", true, grid.x0, x1));
  if (f.has("absorption")) s.zones.push_back(read_zone(f, "absorption", false, grid.x0, x1));
  const double dx_grid = grid.length / (grid.nx - 1);
  for (const RelaxationZoneSpec& z : s.zones) {
    const char* key = z.generation ? "generation" : "absorption";
    if (z.x_end - z.x_begin < 4.0 * dx_grid) {
      f.fail(key, "the zone must span at least 4 columns (" + number_text(4.0 * dx_grid) + " m)");
    }
  }
  if (s.zones.size() == 2 && s.zones[0].x_end > s.zones[1].x_begin &&
      s.zones[1].x_end > s.zones[0].x_begin) {
    f.fail("absorption", "overlaps the generation zone");
  }
}

// The generation zone's target source: over a flat bed at the scene's depth, with the flume's
// current. Null without a generation zone.
WaveSourcePtr read_target(const JsonFields& f, const FnpfSettings& s, double depth, double g,
                          const SourcePolicy& policy) {
  if (f.has("target") != f.has("generation")) {
    f.fail(f.has("target") ? "target" : "generation",
           "a generation zone and a target source go together: give both or neither");
  }
  if (!f.has("target")) return nullptr;
  const RelaxationZoneSpec& zone = s.zones.front();
  // Piecewise linear: flat over the zone iff flat at its ends and at every table point inside.
  bool flat = std::abs(s.bathymetry(zone.x_begin) - depth) <= 1e-9 &&
              std::abs(s.bathymetry(zone.x_end) - depth) <= 1e-9;
  for (std::size_t j = 0; j < s.bathymetry.x.size(); ++j) {
    const double xj = s.bathymetry.x[j];
    if (xj > zone.x_begin && xj < zone.x_end && std::abs(s.bathymetry.h[j] - depth) > 1e-9) flat = false;
  }
  if (!flat) f.fail("generation", "the bed must be flat at the scene's depth over the generation zone");
  const nlohmann::json& ts = f.object("target");
  if (ts.contains("kind") && ts["kind"] == "fnpf") f.fail("target", "cannot itself be \"fnpf\"");
  WaveSourcePtr target = make_source(ts, depth, g, f.path("target"), policy);
  const nlohmann::json target_desc = target->describe();
  const double target_current =
      target_desc.contains("current_value") && target_desc["current_value"].is_number()
          ? target_desc["current_value"].get<double>()
          : 0.0;
  if (std::abs(target_current - s.current) > 1e-9 ||
      (s.current != 0.0 && !target_desc.contains("current_value"))) {
    f.fail("current", "the flume's current (" + number_text(s.current) +
                          " m/s) and the target's Eulerian current must agree (give the target \"current\": "
                          "\"eulerian\" and \"current_value\" equal to it; airy and irregular targets carry none)");
  }
  if (target_desc.value("current", "") == "mass_transport") {
    f.fail("target",
           "\"current\": \"mass_transport\" gives the wave a return current that a closed flume "
           "with an absorber does not carry (a phase error of several percent of T); use "
           "\"eulerian\" (the default)");
  }
  return target;
}

// The ramp, the time step (given, or from a Courant number and the target's celerity) and the
// memory the solver would need.
void read_time_step(const JsonFields& f, FnpfSettings& s, const WaveSource* target, double g) {
  const nlohmann::json target_desc = target ? target->describe() : nlohmann::json();
  const double period = target ? target->period().value_or(0.0) : 0.0;
  s.ramp.duration = f.number_or("ramp", 2.0 * period);
  if (!(s.ramp.duration >= 0.0 && s.ramp.duration < 1e6)) f.fail("ramp", "must be >= 0 [s]");
  double celerity = std::sqrt(g * s.bathymetry.max_depth());
  if (target_desc.contains("celerity")) {
    celerity = target_desc["celerity"].get<double>();
  } else if (target_desc.contains("wavelength") && period > 0.0) {
    celerity = target_desc["wavelength"].get<double>() / period;
  }
  const SigmaGridSpec& grid = s.grid;
  if (f.has("dt") && f.has("courant")) f.fail("dt", "give \"dt\" or \"courant\", not both");
  if (f.has("dt")) {
    s.dt = f.number("dt");
    if (!(s.dt >= 1e-5 && s.dt < 1e3)) f.fail("dt", "must be in [1e-5, 1e3) s");
  } else {
    const double cr = f.number_or("courant", 0.8);
    if (!(cr >= 0.01 && cr <= 4.0)) f.fail("courant", "must be in [0.01, 4]");
    s.dt = cr * (grid.length / (grid.nx - 1)) / celerity;
  }
  // GMRES keeps restart + 1 basis vectors and as many preconditioned ones; the block LU three
  // dense levels x levels blocks per column: refuse what would not fit in a few GB.
  const double bytes = 8.0 * grid.nx * grid.nz * (2.0 * (s.solver.restart + 1) + 20.0) +
                       8.0 * 3.0 * grid.nx * grid.nz * grid.nz;
  if (bytes > 2e9) {
    f.fail("solver", "this grid and restart need about " + number_text(bytes / 1e9) +
                         " GB; use fewer columns, levels or a smaller restart");
  }
}

nlohmann::json describe_settings(const FnpfSettings& s, int order, double depth, const WaveSource* target) {
  const SigmaGridSpec& grid = s.grid;
  nlohmann::json desc = {{"kind", "fnpf"},
                         {"depth", depth},
                         {"x0", grid.x0},
                         {"length", grid.length},
                         {"nx", grid.nx},
                         {"levels", grid.nz},
                         {"dx", grid.length / (grid.nx - 1)},
                         {"dt", s.dt},
                         {"order", order},
                         {"unknowns", grid.nx * grid.nz},
                         {"linear", s.linear},
                         {"current", s.current},
                         {"ramp", s.ramp.duration}};
  if (target) {
    const nlohmann::json target_desc = target->describe();
    desc["target"] = target_desc;
    for (const char* key : {"T", "H", "wavelength"}) {
      if (target_desc.contains(key)) desc[key] = target_desc[key];
    }
  }
  return desc;
}

}  // namespace

WaveSourcePtr make_fnpf(const JsonFields& f, double depth, double g, const SourcePolicy& policy) {
  f.only({"kind", "depth", "length", "x0", "dx", "nx", "levels", "clustering", "order", "dt",
          "courant", "bathymetry", "generation", "absorption", "target", "ramp", "linear",
          "solver", "smoothing", "breaking", "record", "current", "max_catch_up"});
  if (f.has("depth") && std::abs(f.number("depth") - depth) > 1e-9) {
    f.fail("depth", "differs from the scene's depth " + number_text(depth) + " m");
  }
  FnpfSettings s;
  s.g = g;
  const int order = read_grid(f, s.grid);
  // Each of its steps runs where the broker serves every session: its size is the operator's.
  if (static_cast<double>(s.grid.nx) * s.grid.nz > static_cast<double>(policy.max_model_nodes)) {
    f.fail("levels", "the grid has " + std::to_string(s.grid.nx * s.grid.nz) + " nodes, more than the " +
                         std::to_string(policy.max_model_nodes) + " this broker allows (its --max-model-nodes)");
  }
  s.bathymetry = f.has("bathymetry")
                     ? make_bathymetry(f.object("bathymetry"), depth, f.path("bathymetry"))
                     : make_bathymetry({{"kind", "flat"}}, depth, f.path("bathymetry"));
  if (f.has("linear") && !f.any("linear").is_boolean()) f.fail("linear", "expected true or false");
  s.linear = f.has("linear") && f.any("linear").get<bool>();
  s.current = f.number_or("current", 0.0);
  if (!(std::abs(s.current) <= 2.0)) f.fail("current", "must be within +-2 m/s");
  if (s.current != 0.0 && s.linear) f.fail("current", "needs the nonlinear model (\"linear\": false)");
  s.solver = read_solver(f);
  s.smoothing = read_smoothing(f);
  s.breaking = read_breaking(f);
  read_zones(f, s);
  WaveSourcePtr target = read_target(f, s, depth, g, policy);
  read_time_step(f, s, target.get(), g);
  nlohmann::json desc = describe_settings(s, order, depth, target.get());
  std::string record_file;
  int record_every = 1;
  if (f.has("record")) {
    const JsonFields r(f.object("record"), f.path("record"));
    r.only({"file", "every"});
    record_file = r.string("file");
    record_every = integer_in(r, "every", 1, 1, 1000000);
    desc["record"] = {{"file", record_file}, {"every", record_every}};
  }
  const double max_catch_up = f.number_or("max_catch_up", policy.max_catch_up);
  if (!(max_catch_up > 0.0)) f.fail("max_catch_up", "must be positive [s]");
  if (max_catch_up > policy.max_catch_up) {
    f.fail("max_catch_up", number_text(max_catch_up) + " s is more than the " +
                               number_text(policy.max_catch_up) + " s this broker allows (its --max-catch-up)");
  }
  desc["max_catch_up"] = max_catch_up;
  auto source = std::make_unique<FnpfSource>(std::move(s), std::move(target), depth, std::move(desc),
                                             max_catch_up);
  if (!record_file.empty()) {
    try {
      const OpenedFile file = create_for_writing(policy.files, record_file, f.path("record.file"));
      source->record_to(file.path(), record_every);
    } catch (const InputError&) {
      throw;
    } catch (const std::runtime_error& e) {
      f.fail("record", e.what());
    }
  }
  return source;
}

}  // namespace wavebroker::waves::fnpf
