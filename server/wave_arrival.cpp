#include "server/wave_arrival.hpp"

#include <cmath>
#include <numbers>

#include "wave_theory/dispersion.hpp"

namespace wavebroker::server {

double ramp_end(const waves::WaveSource& source) {
  if (!source.ramping(0.0)) return 0.0;
  double hi = 1.0;
  while (source.ramping(hi) && hi < 1e4) hi *= 2.0;
  if (source.ramping(hi)) return hi;
  double lo = 0.0;  // ramping(lo), !ramping(hi)
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (source.ramping(mid) ? lo : hi) = mid;
  }
  return hi;
}

double group_velocity(std::optional<double> period, double depth, double g) {
  if (!period || !(*period > 0.0) || !std::isfinite(*period)) return std::sqrt(g * depth);
  const double omega = 2.0 * std::numbers::pi / *period;
  const double k = waves::solve_dispersion(omega, depth, g);
  const double kd2 = 2.0 * k * depth;
  const double n = kd2 > 700.0 ? 0.5 : 0.5 * (1.0 + kd2 / std::sinh(kd2));
  return n * omega / k;
}

std::vector<double> check_start_times(const waves::WaveSource& source,
                                      const protocol::Scene& scene, double window) {
  const double t_ramp = ramp_end(source);
  const double cg = group_velocity(source.period(), scene.depth, scene.g);
  std::vector<double> out;
  out.reserve(scene.gauge_x.size());
  for (double x : scene.gauge_x) out.push_back(t_ramp + std::abs(x - scene.inlet.x) / cg + window);
  return out;
}

}  // namespace wavebroker::server
