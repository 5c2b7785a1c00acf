#include "sph_client/sph/gauges.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "sph_client/sph/wendland_kernel.hpp"

namespace wavebroker::sph {

template <int D>
double surface_elevation(const Particles<D>& P, const Vec<D>& at, double z_low, double z_high,
                         double h, double dp, double m_fluid, double mass_limit) {
  constexpr int kZ = D - 1;
  const WendlandKernel<D> kernel{h};
  const double R = kernel.support();
  if (!(mass_limit > 0.0)) mass_limit = D == 2 ? 0.4 : 0.5;
  const double threshold = mass_limit * m_fluid;

  // Fluid particles within 2h of the line, sorted by height: each sample then visits only the
  // window of particles within 2h of it in z.
  struct Near {
    double z, r2_side, mV;  // [m], [m^2], m_b V_b [kg m^D]
  };
  std::vector<Near> near;
  for (std::size_t b = 0; b < P.size(); ++b) {
    if (P.kind[b] != ParticleKind::fluid) continue;
    double r2_side = 0.0;
    for (int d = 0; d < kZ; ++d) r2_side += (P.pos[b][d] - at[d]) * (P.pos[b][d] - at[d]);
    if (r2_side < R * R && std::isfinite(P.pos[b][kZ])) {
      near.push_back({P.pos[b][kZ], r2_side, P.mass[b] * P.mass[b] / P.rho[b]});  // m V
    }
  }
  std::sort(near.begin(), near.end(), [](const Near& a, const Near& b) { return a.z < b.z; });

  if (near.empty()) return kNaN;
  // Outside [lowest - 2h, highest + 2h] the summed mass is exactly zero: scan only that range.
  z_low = std::max(z_low, near.front().z - R);
  z_high = std::min(z_high, near.back().z + R);
  if (!(z_high >= z_low)) return kNaN;
  const double step = 0.1 * dp;
  std::size_t first = 0;
  const auto summed_mass = [&](double z) {
    while (first < near.size() && near[first].z < z - R) ++first;
    double M = 0.0;
    for (std::size_t k = first; k < near.size() && near[k].z <= z + R; ++k) {
      const double r2 = near[k].r2_side + (near[k].z - z) * (near[k].z - z);
      if (r2 < R * R) M += near[k].mV * kernel.W(std::sqrt(r2));
    }
    return M;
  };

  bool was_above = false;
  double z_prev = z_low, M_prev = 0.0;
  const long n = static_cast<long>(std::ceil((z_high - z_low) / step));
  for (long i = 0; i <= n; ++i) {
    const double z = std::min(z_low + static_cast<double>(i) * step, z_high);
    const double M = summed_mass(z);
    if (M >= threshold) {
      was_above = true;
    } else if (was_above) {  // first drop below the threshold: interpolate the crossing
      return z_prev + (z - z_prev) * (M_prev - threshold) / (M_prev - M);
    }
    z_prev = z;
    M_prev = M;
  }
  return was_above ? z_high : kNaN;
}

template <int D>
PointSample<D> point_sample(const Particles<D>& P, const TaitEos& eos, double h, const Vec<D>& x) {
  const WendlandKernel<D> kernel{h};
  const double r2max = kernel.support() * kernel.support();
  double sum = 0.0, p = 0.0;
  Vec<D> v = Vec<D>::Zero();
  for (std::size_t b = 0; b < P.size(); ++b) {
    if (P.kind[b] != ParticleKind::fluid) continue;
    const double r2 = (x - P.pos[b]).squaredNorm();
    if (!(r2 < r2max)) continue;
    const double wv = kernel.W(std::sqrt(r2)) * P.mass[b] / P.rho[b];
    sum += wv;
    p += eos.pressure(P.rho[b]) * wv;
    v += wv * P.vel[b];
  }
  PointSample<D> out;
  out.kernel_sum = sum;
  if (sum > 0.0) {
    out.p = p / sum;
    out.v = v / sum;
  }
  return out;
}

template <int D>
double fluid_front(const Particles<D>& P, double z_max) {
  double front = -std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < P.size(); ++b) {
    if (P.kind[b] != ParticleKind::fluid || !P.pos[b].allFinite()) continue;
    if (P.pos[b][D - 1] < z_max) front = std::max(front, P.pos[b][0]);
  }
  return std::isfinite(front) ? front : kNaN;
}

double tait_elastic_energy(const TaitEos& eos, double rho) {
  const double B = eos.B(), g = eos.gamma, r0 = eos.rho0;
  // int_r0^rho B ((r/r0)^g - 1) / r^2 dr with eps = rho/r0 - 1, in a form without cancellation
  // near rho0: B/r0 [((1 + eps)^(g-1) - 1)/(g - 1) - eps/(1 + eps)].
  const double eps = rho / r0 - 1.0;
  return B / r0 * (std::expm1((g - 1.0) * std::log1p(eps)) / (g - 1.0) - eps / (1.0 + eps));
}

template <int D>
EnergyBudget energy_budget(const Particles<D>& P, const TaitEos& eos, const Vec<D>& gravity) {
  EnergyBudget e;
  for (std::size_t b = 0; b < P.size(); ++b) {
    const double m = P.mass[b];
    if (P.kind[b] != ParticleKind::fluid) {
      e.wall_elastic += m * tait_elastic_energy(eos, P.rho[b]);
      continue;
    }
    e.kinetic += 0.5 * m * P.vel[b].squaredNorm();
    e.potential -= m * gravity.dot(P.pos[b]);
    e.elastic += m * tait_elastic_energy(eos, P.rho[b]);
    e.mass += m;
    e.volume += m / P.rho[b];
  }
  return e;
}

template double surface_elevation<2>(const Particles<2>&, const Vec<2>&, double, double, double,
                                     double, double, double);
template double surface_elevation<3>(const Particles<3>&, const Vec<3>&, double, double, double,
                                     double, double, double);
template PointSample<2> point_sample<2>(const Particles<2>&, const TaitEos&, double, const Vec<2>&);
template PointSample<3> point_sample<3>(const Particles<3>&, const TaitEos&, double, const Vec<3>&);
template double fluid_front<2>(const Particles<2>&, double);
template double fluid_front<3>(const Particles<3>&, double);
template EnergyBudget energy_budget<2>(const Particles<2>&, const TaitEos&, const Vec<2>&);
template EnergyBudget energy_budget<3>(const Particles<3>&, const TaitEos&, const Vec<3>&);

}  // namespace wavebroker::sph
