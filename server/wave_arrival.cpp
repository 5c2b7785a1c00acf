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

double source_period(const nlohmann::json& description) {
  for (const char* key : {"T", "Tp"}) {
    if (description.contains(key) && description[key].is_number()) {
      const double period = description[key].get<double>();
      return period > 0.0 && std::isfinite(period) ? period : 0.0;
    }
  }
  return 0.0;
}

double group_velocity(const nlohmann::json& description, double depth, double g) {
  const double shallow = std::sqrt(g * depth);
  const double period = source_period(description);
  if (period == 0.0) return shallow;
  const double omega = 2.0 * std::numbers::pi / period;
  const double k = waves::solve_dispersion(omega, depth, g);
  const double kd2 = 2.0 * k * depth;
  const double n = kd2 > 700.0 ? 0.5 : 0.5 * (1.0 + kd2 / std::sinh(kd2));
  return n * omega / k;
}

std::vector<double> check_start_times(const waves::WaveSource& source,
                                      const nlohmann::json& description,
                                      const protocol::Scene& scene, double window) {
  const double t_ramp = ramp_end(source);
  const double cg = group_velocity(description, scene.depth, scene.g);
  std::vector<double> out;
  out.reserve(scene.gauge_x.size());
  for (double x : scene.gauge_x) out.push_back(t_ramp + std::abs(x - scene.inlet.x) / cg + window);
  return out;
}

}  // namespace wavebroker::server
