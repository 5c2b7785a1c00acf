#include "sph_client/case/case_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

#include "common/format.hpp"
#include "common/input_error.hpp"
#include "common/log.hpp"
#include "sph_client/case/coupled_boundaries.hpp"
#include "sph_client/case/run_outputs.hpp"

namespace wavebroker::sph {

namespace {

using Clock = std::chrono::steady_clock;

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
      throw InputError(std::string("case.coupling.") + key +
                       ": must lie on a lattice face (origin + whole multiples of dp = " +
                       number_text(dp) + " m)");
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
    throw InputError("case.coupling.depth: the fluid is filled up to z = " + number_text(top) +
                     " m, not to the still-water level z_bed + depth = " +
                     number_text(cs.z_bed + cs.depth) + " m");
  }
}

// The particles, bodies and domain box of the case, ready for the solver. The wall correction
// (paper section 3.2) on the floating bodies only: walls and driven bodies keep plain DBC (no
// ghost node; docs/decisions.md). A body's particles are walls until make_bodies takes them,
// which keeps their ghost offsets in the body frame.
RigidBodies<2> prepare(CaseSpec& spec, Geometry2& geo) {
  for (std::size_t b = 0; b < spec.bodies.size(); ++b) {
    if (!spec.bodies[b].motion) continue;
    for (std::size_t i : geo.body_members[b]) geo.particles.ghost[i].setZero();
  }
  RigidBodies<2> bodies = make_bodies(spec.bodies, spec.geometry.bodies, geo, spec.geometry.dp,
                                      spec.solver.interaction.eos.rho0, &spec.warnings);
  for (std::size_t i = 0; i < geo.particles.size(); ++i) {
    if (geo.particles.kind[i] == ParticleKind::wall) geo.particles.ghost[i].setZero();
  }
  spec.solver.wall_correction.enabled = std::any_of(
      spec.bodies.begin(), spec.bodies.end(), [](const BodyCase& b) { return !b.motion; });
  const CouplingSpec& cs = spec.coupling;
  if (cs.enabled) {  // the domain box must hold both buffer zones
    check_coupling_lattice(spec, geo);
    const double W = cs.layers * spec.geometry.dp;
    geo.lower = geo.lower.cwiseMin(Vec<2>(cs.inlet_x - W, cs.z_bed));
    geo.upper = geo.upper.cwiseMax(Vec<2>(cs.outlet_x + W, cs.z_bed + cs.depth));
  }
  finish_case(spec, geo);
  return bodies;
}

void log_bodies(const CaseSpec& spec, const RigidBodies<2>& bodies) {
  const auto log = logger("sph");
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
}

void log_case(const CaseSpec& spec, const Geometry2& geo) {
  const auto log = logger("sph");
  for (const auto& w : spec.warnings) log->warn("{}", w);
  log->info("physics (preset \"{}\"): {}", spec.preset, resolved_physics(spec.solver).dump());
  const auto& prm = spec.solver.interaction;
  const Vec<2>& lo = spec.solver.domain_lower;
  const Vec<2>& hi = spec.solver.domain_upper;
  log->info("case {}: {} fluid + {} wall + {} body particles (dropped: {} fluid points near "
            "walls, {} duplicate wall points), dp = {} m, h = {:.5g} m (h/dp = {:.4g}), c0 = "
            "{:.4g} m/s, B = {:.6g} Pa, domain [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}] m",
            spec.name, geo.fluid_count, geo.wall_count, geo.body_count, geo.fluid_dropped_near_walls,
            geo.walls_dropped_as_duplicates, spec.geometry.dp, prm.h, spec.h_over_dp, prm.eos.c0,
            prm.eos.B(), lo[0], hi[0], lo[1], hi[1]);
  for (const auto& g : spec.gauges) {
    const bool elevation = g.kind == GaugeSpec::Kind::elevation;
    const bool inside = elevation ? g.at[0] >= lo[0] && g.at[0] <= hi[0]
                                  : (g.at.array() >= lo.array()).all() && (g.at.array() <= hi.array()).all();
    if (g.kind != GaugeSpec::Kind::front && !inside) {
      log->warn("gauge {} at x = {:.4g} m lies outside the domain box: it will read NaN", g.name,
                g.at[0]);
    }
  }
}

// The run's progress line every output.progress_every wall seconds, and a warning whenever the
// health counts grow.
class ProgressLog {
 public:
  ProgressLog(const CaseSpec& spec, std::size_t particles)
      : spec_(spec), particles_(particles), last_(Clock::now()) {}

  /// After every step; returns true when the health counts grew.
  bool after_step(const Solver<2>& solver) {
    const Health& h = solver.health();
    const bool worse = h.left_domain > reported_.left_domain ||
                       h.bad_density > reported_.bad_density || h.excluded > reported_.excluded;
    if (worse) {
      const Vec<2>& at = solver.last_excluded_at();
      log_->warn("t = {:.4f} s: {} fluid particles removed so far for leaving the domain box "
                 "({:.4g} kg/m; the last at x = {:.4g} m, z = {:.4g} m), {} with a bad density "
                 "(kept), {} out of the box (kept)",
                 solver.time(), h.excluded, solver.excluded_mass(), at[0], at[1], h.bad_density,
                 h.left_domain);
      reported_ = h;
    }
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (spec_.output.progress_every > 0.0 && since >= spec_.output.progress_every) {
      const double rate = static_cast<double>(solver.steps() - steps_) / since;
      const double sim_rate = (solver.time() - t_) / since;
      log_->info("t = {:.4f} / {:.4f} s ({:.0f} %), step {}, {:.1f} steps/s, {:.2f} M "
                 "particle-steps/s, {} particles, ETA {}",
                 solver.time(), spec_.t_end, 100.0 * solver.time() / spec_.t_end, solver.steps(),
                 rate, rate * static_cast<double>(particles_) * 1e-6, particles_,
                 clock_text((spec_.t_end - solver.time()) / sim_rate));
      last_ = now;
      steps_ = solver.steps();
      t_ = solver.time();
    }
    return worse;
  }

 private:
  const CaseSpec& spec_;
  std::size_t particles_;
  std::shared_ptr<spdlog::logger> log_ = logger("sph");
  Clock::time_point last_;
  std::size_t steps_ = 0;
  double t_ = 0.0;
  Health reported_;
};

// Steps the solver (and the coupling) to t_end, or until a stop request or, with stop_on_lost,
// the first lost particle; returns whether it stopped early.
bool step_to_end(const CaseSpec& spec, Solver<2>& solver, CoupledBoundaries* coupling,
                 RunOutputs& outputs, const std::atomic<bool>* stop) {
  ProgressLog progress(spec, solver.particles().size());
  while (solver.time() < spec.t_end) {
    if (stop && stop->load()) {
      logger("sph")->warn("stop requested at t = {:.4f} s: writing what was recorded",
                          solver.time());
      return true;
    }
    if (coupling) {
      coupling->advance(solver, stop);
    } else {
      solver.step();
    }
    outputs.record(solver);
    if (progress.after_step(solver) && spec.stop_on_lost) return true;
  }
  return false;
}

void log_totals(const CaseSpec& spec, const Solver<2>& solver, const CoupledBoundaries* coupling) {
  const auto log = logger("sph");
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
}

}  // namespace

RunSummary run_case(CaseSpec spec, const std::string& out_dir, const std::atomic<bool>* stop) {
  const auto log = logger("sph");
  Geometry2 geo = fill_geometry(spec.geometry);
  RigidBodies<2> bodies = prepare(spec, geo);
  std::unique_ptr<CoupledBoundaries> coupling;
  if (spec.coupling.enabled) {
    coupling = std::make_unique<CoupledBoundaries>(spec.coupling, spec.solver, spec.geometry.dp,
                                                   geo.particles);
    log->info("open boundaries: {} inlet + outlet buffer particles ({} layers)",
              geo.particles.size() - geo.fluid_count - geo.wall_count - geo.body_count,
              spec.coupling.layers);
  }
  log_bodies(spec, bodies);
  log_case(spec, geo);
  std::filesystem::create_directories(out_dir);
  Solver<2> solver(std::move(geo.particles), spec.solver, std::move(bodies));
  RunOutputs outputs(spec, out_dir, solver, coupling.get());

  RunSummary sum;
  sum.particles = solver.particles().size();
  sum.fluid = geo.fluid_count;
  const auto start = Clock::now();
  try {
    EnergyBudget e0;
    diagnostic_row(solver, e0);
    sum.energy_start = e0.total();
    sum.mass_start = e0.mass;
    if (coupling) coupling->connect(spec.name);
    outputs.record(solver);
    sum.stopped_early = step_to_end(spec, solver, coupling.get(), outputs, stop);
  } catch (...) {
    log->error("run stopped by an error at t = {:.4f} s; writing what was recorded", solver.time());
    if (coupling) {
      try {
        coupling->bye("error");
      } catch (const std::exception&) {  // the connection may be what failed
      }
    }
    try {
      outputs.write_hdf5();
    } catch (const std::exception& h5_error) {  // keep the original error
      log->error("{}", h5_error.what());
    }
    throw;
  }
  outputs.finish(solver);
  outputs.write_hdf5();  // before the bye, which fails if the broker has gone
  if (coupling) coupling->bye(sum.stopped_early ? "stopped" : "done");
  log_totals(spec, solver, coupling.get());
  sum.t_end = solver.time();
  sum.steps = solver.steps();
  sum.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  sum.worst = solver.worst_health();
  sum.energy_end = outputs.energy().total();
  sum.mass_end = outputs.energy().mass;
  log->info("done: t = {:.4f} s in {} steps, {:.1f} s wall ({:.1f} steps/s, {:.2f} M "
            "particle-steps/s); energy {:.6g} -> {:.6g} J/m; worst health: {} out of the domain, "
            "{} bad density, {} removed for leaving the domain; {} VTK snapshots; output in {}",
            sum.t_end, sum.steps, sum.wall_seconds, static_cast<double>(sum.steps) / sum.wall_seconds,
            static_cast<double>(sum.steps * sum.particles) / sum.wall_seconds * 1e-6,
            sum.energy_start, sum.energy_end, sum.worst.left_domain, sum.worst.bad_density,
            sum.worst.excluded, outputs.snapshots(), out_dir);
  return sum;
}

}  // namespace wavebroker::sph
