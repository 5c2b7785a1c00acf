#include "sph_client/sph/time_step.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "common/format.hpp"
#include "common/input_error.hpp"

namespace wavebroker::sph {

void TimeStepCriteria::validate() const {
  if (!(cfl > 0.0 && cfl <= 1.0)) {
    throw InputError("time step: cfl = " + number_text(cfl) + ", expected 0 < cfl <= 1");
  }
  if (!(dt_min >= 0.0) || std::isinf(dt_min)) {
    throw InputError("time step: dt_min = " + number_text(dt_min) +
                     " s, expected a finite value >= 0");
  }
  if (!(dt_max > 0.0)) {
    throw InputError("time step: dt_max = " + number_text(dt_max) + " s, expected > 0");
  }
  if (dt_min > dt_max) {
    throw InputError("time step: dt_min = " + number_text(dt_min) + " s exceeds dt_max = " +
                     number_text(dt_max) + " s");
  }
}

double TimeStepCriteria::dt_unclamped(double h, double c_max, double max_acc,
                                      double max_visc) const {
  assert(h > 0.0 && c_max > 0.0 && max_acc >= 0.0 && max_visc >= 0.0);
  const double dt_f = max_acc > 0.0 ? std::sqrt(h / max_acc)
                                    : std::numeric_limits<double>::infinity();
  const double dt_cv = h / (c_max + h * max_visc);
  return cfl * std::min(dt_f, dt_cv);
}

double TimeStepCriteria::dt(double h, double c_max, double max_acc, double max_visc) const {
  assert(dt_min <= dt_max);
  return std::clamp(dt_unclamped(h, c_max, max_acc, max_visc), dt_min, dt_max);
}

double initial_dt(double h, double c0) {
  assert(h > 0.0 && c0 > 0.0);
  return h / c0;
}

}  // namespace wavebroker::sph
