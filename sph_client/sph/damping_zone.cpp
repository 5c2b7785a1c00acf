#include "sph_client/sph/damping_zone.hpp"

#include <algorithm>

#include "sph_client/sph/parallel.hpp"

namespace wavebroker::sph {

double DampingZone::weight(double s) const {
  const double f = std::clamp((s - x_begin) / (x_end - x_begin), 0.0, 1.0);
  return f * f;
}

template <int D>
void DampingZone::apply(Particles<D>& P, double dt) const {
  parallel_for(P.size(), [&](std::size_t i) {
    if (P.kind[i] != ParticleKind::fluid) return;
    const double w = weight(P.pos[i][axis]);
    if (w > 0.0) P.vel[i] *= std::max(0.0, 1.0 - dt * beta * w);
  });
}

template void DampingZone::apply<2>(Particles<2>&, double) const;
template void DampingZone::apply<3>(Particles<3>&, double) const;

}  // namespace wavebroker::sph
