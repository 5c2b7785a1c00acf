#include "sph_client/sph/damping_zone.hpp"

#include <algorithm>

namespace wavebroker::sph {

double DampingZone::weight(double s) const {
  const double f = std::clamp((s - x_begin) / (x_end - x_begin), 0.0, 1.0);
  return f * f;
}

template <int D>
void DampingZone::apply(Particles<D>& P, double dt) const {
  const auto n = static_cast<std::ptrdiff_t>(P.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (P.kind[i] != ParticleKind::fluid) continue;
    const double w = weight(P.pos[i][axis]);
    if (w > 0.0) P.vel[i] *= std::max(0.0, 1.0 - dt * beta * w);
  }
}

template void DampingZone::apply<2>(Particles<2>&, double) const;
template void DampingZone::apply<3>(Particles<3>&, double) const;

}  // namespace wavebroker::sph
