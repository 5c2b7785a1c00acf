#include "wave_sources/fnpf/relaxation_zone.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wavebroker::waves::fnpf {

double relaxation_weight(RelaxationShape shape, double exponent, double xh) {
  xh = std::clamp(xh, 0.0, 1.0);
  if (shape == RelaxationShape::polynomial) return 1.0 - std::pow(xh, exponent);
  return 1.0 - (std::exp(std::pow(xh, exponent)) - 1.0) / (std::numbers::e - 1.0);
}

RelaxationZone::RelaxationZone(const RelaxationZoneSpec& s, std::span<const double> x) : spec(s) {
  const double width = s.x_end - s.x_begin;
  int last = -1;
  first = -1;
  for (int i = 0; i < static_cast<int>(x.size()); ++i) {
    if (x[i] < s.x_begin - 1e-12 || x[i] > s.x_end + 1e-12) continue;
    if (first < 0) first = i;
    last = i;
  }
  if (first < 0) {
    first = 0;
    return;
  }
  for (int i = first; i <= last; ++i) {
    const double xh = s.outer_at_begin ? (s.x_end - x[i]) / width : (x[i] - s.x_begin) / width;
    target_weight.push_back(1.0 - relaxation_weight(s.shape, s.exponent, xh));
  }
}

void RelaxationZone::blend(std::span<double> field, std::span<const double> target) const {
  for (int j = 0; j < size(); ++j) {
    double& f = field[first + j];
    f += target_weight[j] * (target[j] - f);
  }
}

}  // namespace wavebroker::waves::fnpf
