#include "sph_client/case/run_outputs.hpp"

#include <cmath>

#include "sph_client/case/floating_bodies.hpp"

namespace wavebroker::sph {

bool Schedule::due(double t) {
  if (every_ <= 0.0) return true;
  if (t + 1e-12 < next_) return false;
  next_ = (std::floor(t / every_ + 1e-9) + 1.0) * every_;
  return true;
}

namespace {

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

std::vector<double> case_gauge_row(const CaseSpec& spec, const Solver<2>& solver) {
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

}  // namespace

std::vector<double> diagnostic_row(const Solver<2>& solver, EnergyBudget& e) {
  const auto& prm = solver.config().interaction;
  e = energy_budget<2>(solver.particles(), prm.eos, prm.gravity);
  std::size_t fluid = 0;
  for (auto k : solver.particles().kind) fluid += k == ParticleKind::fluid;
  return {solver.time(), static_cast<double>(solver.steps()), solver.last_dt(), e.kinetic,
          e.potential, e.elastic, e.wall_elastic, e.total(), e.mass, e.volume,
          static_cast<double>(fluid), static_cast<double>(solver.health().left_domain),
          static_cast<double>(solver.health().bad_density),
          static_cast<double>(solver.health().excluded), solver.excluded_mass()};
}


RunOutputs::RunOutputs(const CaseSpec& spec, const std::string& out_dir, const Solver<2>& solver,
                       const CoupledBoundaries* coupling)
    : spec_(spec),
      out_dir_(out_dir),
      coupling_(coupling),
      gauges_(out_dir + "/gauges.csv",
              [&] {
                std::vector<Column> cols = gauge_columns(spec);
                if (coupling) {
                  for (const auto& c : coupling->columns()) cols.push_back(c);
                }
                return cols;
              }()),
      diagnostics_(out_dir + "/diagnostics.csv", kDiagnosticColumns),
      gauge_due_(spec.output.gauges_every),
      diag_due_(spec.output.diagnostics_every),
      vtk_due_(spec.output.vtk_every) {
  // body.csv for the first body, body_<name>.csv for the others.
  for (std::size_t b = 0; b < solver.bodies().size(); ++b) {
    const std::string file = b == 0 ? "body" : "body_" + solver.bodies().spec(b).name;
    bodies_.emplace_back(out_dir + "/" + file + ".csv", body_columns());
    body_names_.push_back(solver.bodies().spec(b).name);
  }
  if (spec.output.vtk_every > 0.0) vtk_.emplace(out_dir, "particles");
}

void RunOutputs::gauge_row(const Solver<2>& solver) {
  std::vector<double> row = case_gauge_row(spec_, solver);
  if (coupling_) {
    for (double v : coupling_->values()) row.push_back(v);
  }
  gauges_.append(row);
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    bodies_[b].append(body_row(solver.bodies(), b, solver.time()));
  }
  gauge_step_ = solver.steps();
}

void RunOutputs::record(const Solver<2>& solver) {
  if (gauge_due_.due(solver.time())) gauge_row(solver);
  if (diag_due_.due(solver.time())) {
    diagnostics_.append(diagnostic_row(solver, energy_));
    diag_step_ = solver.steps();
  }
  if (vtk_ && vtk_due_.due(solver.time())) {
    vtk_->write<2>(solver.particles(), solver.config().interaction.eos, solver.time());
    vtk_step_ = solver.steps();
  }
}

void RunOutputs::finish(const Solver<2>& solver) {
  if (gauge_step_ != solver.steps()) gauge_row(solver);
  if (diag_step_ != solver.steps()) diagnostics_.append(diagnostic_row(solver, energy_));
  if (vtk_ && vtk_step_ != solver.steps()) {
    vtk_->write<2>(solver.particles(), solver.config().interaction.eos, solver.time());
  }
  diagnostic_row(solver, energy_);
}

void RunOutputs::write_hdf5() const {
  const std::string h5 = out_dir_ + "/run.h5";
  gauges_.write_hdf5(h5, "gauges", true);
  diagnostics_.write_hdf5(h5, "diagnostics", false);
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    bodies_[b].write_hdf5(h5, "body_" + body_names_[b], false);
  }
}

}  // namespace wavebroker::sph
