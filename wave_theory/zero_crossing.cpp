#include "wave_theory/zero_crossing.hpp"

#include <algorithm>
#include <limits>

namespace wavebroker::waves {

void ZeroUpCrossings::add(double eta) {
  // An up-crossing of 0 between the previous sample and this one ends a wave (if one began).
  if (have_prev && prev < 0.0 && eta >= 0.0) {
    if (have_crossing) {
      sum_H += hi - lo;
      ++waves;
    }
    have_crossing = true;
    hi = lo = eta;
  } else {
    hi = std::max(hi, eta);
    lo = std::min(lo, eta);
  }
  prev = eta;
  have_prev = true;
}

double ZeroUpCrossings::mean_height() const {
  return waves > 0 ? sum_H / waves : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace wavebroker::waves
