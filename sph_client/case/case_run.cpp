#include "sph_client/case/case_run.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>

#include "common/input_error.hpp"
#include "common/log.hpp"
#include "sph_client/case/coupled_boundaries.hpp"
#include "sph_client/case/table_output.hpp"
#include "sph_client/case/vtk_writer.hpp"
#include "sph_client/sph/gauges.hpp"

namespace wavebroker::sph {

namespace {

using Clock = std::chrono::steady_clock;

// Output on a fixed grid of simulated times: due() once the time passes the next grid point
// (every = 0: every step).
class Schedule {
 public:
  explicit Schedule(double every) : every_(every) {}
  bool due(double t) {
    if (every_ <= 0.0) return true;
    if (t + 1e-12 < next_) return false;
    next_ = (std::floor(t / every_ + 1e-9) + 1.0) * every_;
    return true;
  }
  bool enabled() const { return every_ > 0.0; }

 private:
  double every_;
  double next_ = 0.0;
};

std::vector<Column> gauge_columns(const CaseSpec& spec) {
  std::vector<Column> cols{{"t", "s"}};
  for (const auto& g : spec.gauges) {
    switch (g.kind) {
      case GaugeSpec::Kind::velocity:
        cols.push_back({g.name + "_u", "m/s"});
        cols.push_back({g.name + "_w", "m/s"});
        break;
      case GaugeSpec::Kind::pressure: cols.push_back({g.name, "Pa"}); break;
      case GaugeSpec::Kind::elevation:
      case GaugeSpec::Kind::front: cols.push_back({g.name, "m"}); break;
    }
  }
  return cols;
}

std::vector<double> gauge_row(const CaseSpec& spec, const Solver<2>& solver) {
  const auto& P = solver.particles();
  const auto& prm = spec.solver.interaction;
  const double dp = spec.geometry.dp;
  std::vector<double> row{solver.time()};
  for (const auto& g : spec.gauges) {
    switch (g.kind) {
      case GaugeSpec::Kind::elevation:
        row.push_back(surface_elevation<2>(P, g.at, spec.solver.domain_lower[1],
                                           spec.solver.domain_upper[1], prm.h, dp,
                                           prm.eos.rho0 * dp * dp));
        break;
      case GaugeSpec::Kind::pressure:
        row.push_back(point_sample<2>(P, prm.eos, prm.h, g.at).p);
        break;
      case GaugeSpec::Kind::velocity: {
        const auto s = point_sample<2>(P, prm.eos, prm.h, g.at);
        row.push_back(s.v[0]);
        row.push_back(s.v[1]);
        break;
      }
      case GaugeSpec::Kind::front:
        row.push_back(fluid_front<2>(P, g.z_max));
        break;
    }
  }
  return row;
}

// Energies per metre of span (2-D), sph/gauges.hpp.
const std::vector<Column> kDiagnosticColumns = {
    {"t", "s"},           {"step", "-"},          {"dt", "s"},          {"kinetic", "J/m"},
    {"potential", "J/m"}, {"elastic", "J/m"},     {"wall_elastic", "J/m"}, {"total", "J/m"},
    {"fluid_mass", "kg/m"}, {"fluid_volume", "m^2"}, {"fluid", "-"},   {"left_domain", "-"},
    {"bad_density", "-"}, {"excluded", "-"},      {"excluded_mass", "kg/m"}};

std::vector<double> diagnostic_row(const CaseSpec& spec, const Solver<2>& solver, EnergyBudget& e) {
  e = energy_budget<2>(solver.particles(), spec.solver.interaction.eos, spec.solver.interaction.gravity);
  std::size_t fluid = 0;
  for (auto k : solver.particles().kind) fluid += k == ParticleKind::fluid;
  return {solver.time(), static_cast<double>(solver.steps()), solver.last_dt(), e.kinetic,
          e.potential, e.elastic, e.wall_elastic, e.total(), e.mass, e.volume,
          static_cast<double>(fluid), static_cast<double>(solver.health().left_domain),
          static_cast<double>(solver.health().bad_density),
          static_cast<double>(solver.health().excluded), solver.excluded_mass()};
}

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

// The buffer zones continue the fluid's lattice: thresholds and bed on lattice faces, and the
// fluid filled up to the declared still-water level (else the gauges read a constant offset and
// absorption turns it into a current).
void check_coupling_lattice(const CaseSpec& spec, const Geometry2& geo) {
  const CouplingSpec& cs = spec.coupling;
  const double dp = spec.geometry.dp;
  const auto on_face = [&](double v, double origin, const char* key) {
    const double c = (v - origin) / dp;
    if (!(std::abs(c - std::round(c)) <= 1e-6)) {
      throw InputError(std::string("case.coupling.") + key + ": must lie on a lattice face (origin + whole multiples of dp = " +
                       std::to_string(dp) + " m)");
    }
  };
  on_face(cs.inlet_x, spec.geometry.origin[0], "inlet_x");
  on_face(cs.outlet_x, spec.geometry.origin[0], "outlet_x");
  on_face(cs.z_bed, spec.geometry.origin[1], "z_bed");
  on_face(cs.z_bed + cs.depth, spec.geometry.origin[1], "depth");
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < geo.fluid_count; ++i) top = std::max(top, geo.particles.pos[i][1]);
  top += 0.5 * dp;
  if (!(std::abs(top - (cs.z_bed + cs.depth)) <= 0.01 * dp)) {
    throw InputError("case.coupling.depth: the fluid is filled up to z = " + std::to_string(top) +
                     " m, not to the still-water level z_bed + depth = " +
                     std::to_string(cs.z_bed + cs.depth) + " m");
  }
}

}  // namespace

RunSummary run_case(CaseSpec spec, const std::string& out_dir, const std::atomic<bool>* stop) {
  const auto log = logger("sph");
  Geometry2 geo = fill_geometry(spec.geometry);
  // The wall correction (paper section 3.2) on the floating bodies only: walls and driven bodies
  // keep plain DBC (no ghost node). docs/decisions.md has the runs behind it. A body's particles
  // are walls until make_bodies takes them, which keeps their ghost offsets in the body frame.
  for (std::size_t b = 0; b < spec.bodies.size(); ++b) {
    if (!spec.bodies[b].motion) continue;
    for (std::size_t i : geo.body_members[b]) geo.particles.ghost[i].setZero();
  }
  RigidBodies<2> bodies = make_bodies(spec.bodies, spec.geometry.bodies, geo, spec.geometry.dp,
                                      spec.solver.interaction.eos.rho0, &spec.warnings);
  for (std::size_t i = 0; i < geo.particles.size(); ++i) {
    if (geo.particles.kind[i] == ParticleKind::wall) geo.particles.ghost[i].setZero();
  }
  spec.solver.wall_correction.enabled =
      std::any_of(spec.bodies.begin(), spec.bodies.end(), [](const BodyCase& b) { return !b.motion; });
  const CouplingSpec& cs = spec.coupling;
  if (cs.enabled) {  // the domain box must hold both buffer zones
    check_coupling_lattice(spec, geo);
    const double W = cs.layers * spec.geometry.dp;
    geo.lower = geo.lower.cwiseMin(Vec<2>(cs.inlet_x - W, cs.z_bed));
    geo.upper = geo.upper.cwiseMax(Vec<2>(cs.outlet_x + W, cs.z_bed + cs.depth));
  }
  finish_case(spec, geo);
  std::unique_ptr<CoupledBoundaries> coupling;
  if (cs.enabled) {
    coupling = std::make_unique<CoupledBoundaries>(cs, spec.solver, spec.geometry.dp, geo.particles);
    log->info("open boundaries: {} inlet + outlet buffer particles ({} layers)",
              geo.particles.size() - geo.fluid_count - geo.wall_count - geo.body_count, cs.layers);
  }
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const BodySpec<2>& bs = bodies.spec(b);
    if (bs.driven) {
      const auto& motion = spec.bodies[b].motion;
      log->info("body {}: {} particles, driven (centre ({:.5g}, {:.5g}) m at rest): {}", bs.name,
                bodies.particle_count(b), bs.centre[0], bs.centre[1],
                motion ? motion->describe() : std::string("prescribed motion"));
      continue;
    }
    log->info("body {}: {} particles, mass {:.5g} kg/m, centre of mass ({:.5g}, {:.5g}) m, "
              "inertia {:.5g} kg m^2/m{}{}{}",
              bs.name, bodies.particle_count(b), bs.mass, bs.centre[0], bs.centre[1],
              bs.inertia(0, 0), bs.fixed[0] ? ", x fixed" : "", bs.fixed[1] ? ", z fixed" : "",
              bs.fixed[2] ? ", theta fixed" : "");
  }
  for (const auto& w : spec.warnings) log->warn("{}", w);
  log->info("physics (preset \"{}\"): {}", spec.preset, resolved_physics(spec.solver).dump());
  const auto& prm = spec.solver.interaction;
  log->info("case {}: {} fluid + {} wall + {} body particles (dropped: {} fluid points near "
            "walls, {} duplicate wall points), dp = {} m, h = {:.5g} m (h/dp = {:.4g}), c0 = "
            "{:.4g} m/s, B = {:.6g} Pa, domain [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}] m",
            spec.name, geo.fluid_count, geo.wall_count, geo.body_count, geo.fluid_dropped_near_walls,
            geo.walls_dropped_as_duplicates, spec.geometry.dp, prm.h, spec.h_over_dp, prm.eos.c0,
            prm.eos.B(), spec.solver.domain_lower[0], spec.solver.domain_upper[0],
            spec.solver.domain_lower[1], spec.solver.domain_upper[1]);

  for (const auto& g : spec.gauges) {
    const bool inside = (g.at.array() >= spec.solver.domain_lower.array()).all() &&
                        (g.at.array() <= spec.solver.domain_upper.array()).all();
    if (g.kind != GaugeSpec::Kind::front && !inside && g.kind != GaugeSpec::Kind::elevation) {
      log->warn("gauge {} at ({}, {}) lies outside the domain box: it will read NaN", g.name,
                g.at[0], g.at[1]);
    }
    if (g.kind == GaugeSpec::Kind::elevation &&
        !(g.at[0] >= spec.solver.domain_lower[0] && g.at[0] <= spec.solver.domain_upper[0])) {
      log->warn("elevation gauge {} at x = {} lies outside the domain box: it will read NaN",
                g.name, g.at[0]);
    }
  }
  std::filesystem::create_directories(out_dir);
  Solver<2> solver(std::move(geo.particles), spec.solver, std::move(bodies));
  // body.csv for the first body, body_<name>.csv for the others.
  std::vector<TableOutput> body_tables;
  for (std::size_t b = 0; b < solver.bodies().size(); ++b) {
    const std::string file = b == 0 ? "body" : "body_" + solver.bodies().spec(b).name;
    body_tables.emplace_back(out_dir + "/" + file + ".csv", body_columns());
  }
  std::vector<Column> gauge_cols = gauge_columns(spec);
  if (coupling) {
    for (const auto& c : coupling->columns()) gauge_cols.push_back(c);
  }
  TableOutput gauges(out_dir + "/gauges.csv", gauge_cols);
  TableOutput diagnostics(out_dir + "/diagnostics.csv", kDiagnosticColumns);
  std::optional<VtkSeriesWriter> vtk;
  if (spec.output.vtk_every > 0.0) vtk.emplace(out_dir, "particles");
  Schedule gauge_due(spec.output.gauges_every), diag_due(spec.output.diagnostics_every),
      vtk_due(spec.output.vtk_every);

  RunSummary sum;
  sum.particles = solver.particles().size();
  sum.fluid = geo.fluid_count;
  EnergyBudget e;
  std::size_t gauge_step = SIZE_MAX, diag_step = SIZE_MAX, vtk_step = SIZE_MAX;  // last written
  const auto record = [&] {
    if (gauge_due.due(solver.time())) {
      std::vector<double> row = gauge_row(spec, solver);
      if (coupling) {
        for (double v : coupling->values()) row.push_back(v);
      }
      gauges.append(row);
      for (std::size_t b = 0; b < body_tables.size(); ++b) {
        body_tables[b].append(body_row(solver.bodies(), b, solver.time()));
      }
      gauge_step = solver.steps();
    }
    if (diag_due.due(solver.time())) {
      diagnostics.append(diagnostic_row(spec, solver, e));
      diag_step = solver.steps();
    }
    if (vtk && vtk_due.due(solver.time())) {
      vtk->write<2>(solver.particles(), prm.eos, solver.time());
      vtk_step = solver.steps();
    }
  };
  const auto write_h5 = [&] {
    const std::string h5 = out_dir + "/run.h5";
    gauges.write_hdf5(h5, "gauges", true);
    diagnostics.write_hdf5(h5, "diagnostics", false);
    for (std::size_t b = 0; b < body_tables.size(); ++b) {
      body_tables[b].write_hdf5(h5, "body_" + solver.bodies().spec(b).name, false);
    }
  };

  const auto start = Clock::now();
  auto last_progress = start;
  std::size_t steps_at_last = 0;
  double t_at_last = 0.0;
  Health reported;
  try {
    diagnostic_row(spec, solver, e);
    sum.energy_start = e.total();
    sum.mass_start = e.mass;
    if (coupling) coupling->connect(spec.name);
    record();
    while (solver.time() < spec.t_end) {
      if (stop && stop->load()) {
        log->warn("stop requested at t = {:.4f} s: writing what was recorded", solver.time());
        sum.stopped_early = true;
        break;
      }
      if (coupling) {
        coupling->advance(solver, stop);
      } else {
        solver.step();
      }
      record();
      const Health& h = solver.health();
      if (h.left_domain > reported.left_domain || h.bad_density > reported.bad_density ||
          h.excluded > reported.excluded) {
        const Vec<2>& at = solver.last_excluded_at();
        log->warn("t = {:.4f} s: {} fluid particles removed so far for leaving the domain box "
                  "({:.4g} kg/m; the last at x = {:.4g} m, z = {:.4g} m), {} with a bad density "
                  "(kept), {} out of the box (kept)",
                  solver.time(), h.excluded, solver.excluded_mass(), at[0], at[1], h.bad_density,
                  h.left_domain);
        reported = h;
        if (spec.stop_on_lost) {
          sum.stopped_early = true;
          break;
        }
      }
      const auto now = Clock::now();
      const double since = std::chrono::duration<double>(now - last_progress).count();
      if (spec.output.progress_every > 0.0 && since >= spec.output.progress_every) {
        const double rate = static_cast<double>(solver.steps() - steps_at_last) / since;
        const double sim_rate = (solver.time() - t_at_last) / since;
        log->info("t = {:.4f} / {:.4f} s ({:.0f} %), step {}, {:.1f} steps/s, {:.2f} M "
                  "particle-steps/s, {} particles, ETA {}",
                  solver.time(), spec.t_end, 100.0 * solver.time() / spec.t_end, solver.steps(),
                  rate, rate * static_cast<double>(sum.particles) * 1e-6, sum.particles,
                  clock_text((spec.t_end - solver.time()) / sim_rate));
        last_progress = now;
        steps_at_last = solver.steps();
        t_at_last = solver.time();
      }
    }
  } catch (...) {
    log->error("run stopped by an error at t = {:.4f} s; writing what was recorded", solver.time());
    if (coupling) {
      try {
        coupling->bye("error");
      } catch (const std::exception&) {  // the connection may be what failed
      }
    }
    try {
      write_h5();
    } catch (const std::exception& h5_error) {  // keep the original error
      log->error("{}", h5_error.what());
    }
    throw;
  }
  // A final row and snapshot at the end time, unless the last step already wrote them.
  if (gauge_step != solver.steps()) {
    std::vector<double> row = gauge_row(spec, solver);
    if (coupling) {
      for (double v : coupling->values()) row.push_back(v);
    }
    gauges.append(row);
    for (std::size_t b = 0; b < body_tables.size(); ++b) {
      body_tables[b].append(body_row(solver.bodies(), b, solver.time()));
    }
  }
  if (diag_step != solver.steps()) diagnostics.append(diagnostic_row(spec, solver, e));
  if (vtk && vtk_step != solver.steps()) vtk->write<2>(solver.particles(), prm.eos, solver.time());
  e = energy_budget<2>(solver.particles(), prm.eos, prm.gravity);
  if (coupling) coupling->bye(sum.stopped_early ? "stopped" : "done");
  write_h5();
  if (coupling) {
    const auto& c = coupling->zones().totals();
    log->info("open boundaries: inflow {} ({:.4g} kg/m), outflow {} ({:.4g} kg/m), created {}, "
              "removed {}, lost {}, replacements skipped (site occupied) {}; {} coupling steps "
              "corrected by active absorption",
              c.inflow, c.inflow_kg, c.outflow, c.outflow_kg, c.created, c.removed, c.lost,
              c.skipped, coupling->absorbed_steps());
  }

  if (solver.config().shifting.enabled()) {
    const ShiftingStats& sh = solver.shifting_totals();
    log->info("particle shifting: {} particle-steps shifted, {} left alone at the free surface; "
              "largest single shift {:.3g} dp",
              sh.shifted, sh.free_surface, sh.max_shift / spec.geometry.dp);
  }
  sum.t_end = solver.time();
  sum.steps = solver.steps();
  sum.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  sum.worst = solver.worst_health();
  sum.energy_end = e.total();
  sum.mass_end = e.mass;
  log->info("done: t = {:.4f} s in {} steps, {:.1f} s wall ({:.1f} steps/s, {:.2f} M "
            "particle-steps/s); energy {:.6g} -> {:.6g} J/m; worst health: {} out of the domain, "
            "{} bad density, {} removed for leaving the domain; {} VTK snapshots; output in {}",
            sum.t_end, sum.steps, sum.wall_seconds, static_cast<double>(sum.steps) / sum.wall_seconds,
            static_cast<double>(sum.steps * sum.particles) / sum.wall_seconds * 1e-6,
            sum.energy_start, sum.energy_end, sum.worst.left_domain, sum.worst.bad_density,
            sum.worst.excluded,
            vtk ? vtk->snapshots() : 0, out_dir);
  return sum;
}

}  // namespace wavebroker::sph
