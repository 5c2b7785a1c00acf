#include "wave_sources/fnpf/savitzky_golay.hpp"

#include <cassert>

#include <Eigen/Dense>

namespace wavebroker::waves::fnpf {

std::vector<double> savitzky_golay_weights(int points, int order) {
  assert(points % 2 == 1 && order < points && order >= 0);
  const int half = points / 2;
  // Value at 0 of the least-squares fit: first row of the pseudo-inverse of V_jq = s_j^q, with
  // s_j = (j - half) / half in [-1, 1] (the value at 0 does not depend on the scale).
  Eigen::MatrixXd v(points, order + 1);
  for (int j = 0; j < points; ++j) {
    const double s = half > 0 ? static_cast<double>(j - half) / half : 0.0;
    double p = 1.0;
    for (int q = 0; q <= order; ++q, p *= s) v(j, q) = p;
  }
  const Eigen::MatrixXd pinv = v.completeOrthogonalDecomposition().pseudoInverse();
  std::vector<double> w(points);
  for (int j = 0; j < points; ++j) w[j] = pinv(0, j);
  return w;
}

void savitzky_golay_smooth(std::span<double> f, const std::vector<double>& weights,
                           std::vector<double>& scratch) {
  const int n = static_cast<int>(f.size());
  const int points = static_cast<int>(weights.size()), half = points / 2;
  scratch.assign(f.begin(), f.end());
  for (int i = half; i < n - half; ++i) {
    double s = 0.0;
    for (int j = 0; j < points; ++j) s += weights[j] * scratch[i - half + j];
    f[i] = s;
  }
}

}  // namespace wavebroker::waves::fnpf
