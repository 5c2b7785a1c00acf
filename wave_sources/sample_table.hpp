#pragma once
// A source sampled on a time grid at one x, as CSV: what `wavebroker sample` prints so a user can
// check a source before spending hours of SPH on it.
//
//   t,eta,u@z1,...,u@zn,w@z1,...,w@zn
// At several x (one run of a time-stepping source serves them all) a column x follows t, with
// one row per time and position:  t,x,eta,u@z1,...
// Levels above the instantaneous surface (or below the bed) are left empty: there is no water.

#include <ostream>
#include <vector>

#include "wave_sources/wave_source.hpp"

namespace wavebroker::waves {

struct SampleGrid {
  std::vector<double> x;          ///< [m] one or more positions
  double t0 = 0.0, t1 = 0.0;      ///< [s] first and last time (t1 included when on the grid)
  double dt = 0.0;                ///< [s] > 0
  std::vector<double> z;          ///< [m] levels, up from still water level
};

/// Writes the header and one row per time; advances the source through the times in order.
void write_sample_csv(WaveSource& source, const SampleGrid& grid, std::ostream& out);

}  // namespace wavebroker::waves
