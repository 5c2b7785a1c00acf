#pragma once
// What a case run writes into its output folder (case_run.hpp lists the files): gauges.csv
// (the case's gauges, and the coupled gauges' eta sent and the source's eta), diagnostics.csv,
// body.csv / body_<name>.csv, the VTK series, each on its schedule of simulated times, and
// run.h5 with the same tables.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sph_client/case/case_file.hpp"
#include "sph_client/case/coupled_boundaries.hpp"
#include "sph_client/case/table_output.hpp"
#include "sph_client/case/vtk_writer.hpp"
#include "sph_client/sph/gauges.hpp"
#include "sph_client/sph/solver.hpp"

namespace wavebroker::sph {

// Output on a fixed grid of simulated times: due() once the time passes the next grid point
// (every = 0: every step).
class Schedule {
 public:
  explicit Schedule(double every) : every_(every) {}
  bool due(double t);

 private:
  double every_;
  double next_ = 0.0;
};

class RunOutputs {
 public:
  /// Creates the tables in out_dir (which must exist) for the case, its coupling (may be null)
  /// and the solver's bodies.
  RunOutputs(const CaseSpec& spec, const std::string& out_dir, const Solver<2>& solver,
             const CoupledBoundaries* coupling);
  /// The rows and snapshot due at the solver's time.
  void record(const Solver<2>& solver);
  /// The last row and snapshot at the end time, unless the last step wrote them.
  void finish(const Solver<2>& solver);
  /// The tables into out_dir/run.h5.
  void write_hdf5() const;
  /// The energy budget of the last diagnostics row.
  const EnergyBudget& energy() const { return energy_; }
  std::size_t snapshots() const { return vtk_ ? vtk_->snapshots() : 0; }

 private:
  void gauge_row(const Solver<2>& solver);

  const CaseSpec& spec_;
  std::string out_dir_;
  const CoupledBoundaries* coupling_;
  std::vector<TableOutput> bodies_;
  std::vector<std::string> body_names_;
  TableOutput gauges_, diagnostics_;
  std::optional<VtkSeriesWriter> vtk_;
  Schedule gauge_due_, diag_due_, vtk_due_;
  std::size_t gauge_step_ = SIZE_MAX, diag_step_ = SIZE_MAX, vtk_step_ = SIZE_MAX;  // last written
  EnergyBudget energy_;
};

/// The diagnostics row of the solver's state; its energy budget in e.
std::vector<double> diagnostic_row(const Solver<2>& solver, EnergyBudget& e);

}  // namespace wavebroker::sph
