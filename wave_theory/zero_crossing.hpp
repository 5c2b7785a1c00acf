#pragma once
// Zero-up-crossing wave heights of a sampled elevation signal: a wave runs from one up-crossing
// of the reference level to the next, its height is the crest minus the trough between them.
// Fed one sample at a time, so a monitor can carry it across its windows (clear_totals()
// restarts the sums, not the crossing in progress). Used by the broker's live checks, the FNPF
// tests and bench/fnpf_bench.cpp.

#include <cstdint>

namespace wavebroker::waves {

struct ZeroUpCrossings {
  double prev = 0.0, hi = 0.0, lo = 0.0;
  bool have_prev = false, have_crossing = false;
  double sum_H = 0.0;        ///< [m] heights of the completed waves
  std::uint32_t waves = 0;   ///< completed waves

  /// One sample [m], relative to the reference level (subtract a mean level first to cross it).
  void add(double eta);
  /// Mean height of the completed waves [m]; NaN when none completed.
  double mean_height() const;
  void clear_totals() {
    sum_H = 0.0;
    waves = 0;
  }
};

}  // namespace wavebroker::waves
