#pragma once
// The stand-alone run of a case file (`sph_client --case FILE.json --out DIR`): fill the
// geometry, step the solver to t_end, and write into DIR
//
//   gauges.csv       t, then one column per gauge (a velocity gauge gives <name>_u, <name>_w):
//                    elevation z of the free surface [m], pressure [Pa], velocity [m/s], front [m]
//   diagnostics.csv  t, step, dt, energies [J/m], fluid mass [kg/m] and volume [m^2], particle
//                    counts and health (fluid out of the domain, bad density)
//   run.h5           the same two tables as datasets /gauges and /diagnostics
//   particles.pvd    ParaView series of particles_NNNNN.vtu snapshots (output.vtk_every)
//
// plus a progress line on the log every output.progress_every wall seconds. A stop request (the
// flag, set by SIGINT/SIGTERM in main) or an error ends the run after writing what was recorded.

#include <atomic>
#include <cstddef>
#include <string>

#include "sph_client/case/case_file.hpp"

namespace wavebroker::sph {

struct RunSummary {
  double t_end = 0.0;            ///< simulated time reached [s]
  std::size_t steps = 0;
  double wall_seconds = 0.0;
  std::size_t particles = 0, fluid = 0;
  Health worst;                  ///< largest health counts seen
  double energy_start = 0.0, energy_end = 0.0;  ///< EnergyBudget::total() [J/m]
  double mass_start = 0.0, mass_end = 0.0;      ///< fluid mass [kg/m]
  bool stopped_early = false;    ///< stop requested, or stop_on_lost triggered
};

/// Runs the case; `stop` (may be null) is polled every step. Throws InputError for a bad case,
/// std::runtime_error when DIR cannot be written.
RunSummary run_case(CaseSpec spec, const std::string& out_dir,
                    const std::atomic<bool>* stop = nullptr);

}  // namespace wavebroker::sph
