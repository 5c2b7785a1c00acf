#include "sph_client/sph/buffer_zone.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/input_error.hpp"

namespace wavebroker::sph {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("open_boundary.zone." + what);
}

}  // namespace

template <int D>
BufferZone<D>::BufferZone(const BufferZoneSpec& spec) : spec_(spec) {
  require(spec.kind == ParticleKind::inlet || spec.kind == ParticleKind::outlet,
          "kind: expected inlet or outlet");
  require(spec.layers >= 1, "layers: expected >= 1, got " + std::to_string(spec.layers));
  require(spec.dp > 0.0 && std::isfinite(spec.dp), "dp: expected a positive number [m]");
  require(std::isfinite(spec.x_threshold), "x_threshold: expected a finite number [m]");
  require(std::isfinite(spec.z_bed) && std::isfinite(spec.z_top) && spec.z_top > spec.z_bed,
          "z_top: expected z_top > z_bed [m]");
}

template <int D>
Vec<D> BufferZone<D>::replacement(const Vec<D>& x) const {
  Vec<D> r = x;
  r[0] += outward() * width();
  return r;
}

template <int D>
Vec<D> BufferZone<D>::ghost_node(const Vec<D>& x) const {
  Vec<D> g = x;
  g[0] -= 2.0 * depth(x) * outward();
  return g;
}

template <int D>
std::vector<Vec<D>> BufferZone<D>::lattice_sites(double z_surface, double min_depth) const {
  static_assert(D == 2, "BufferZone::lattice_sites: 2-D only");
  std::vector<Vec<D>> sites;
  const double dp = spec_.dp;
  const double z_max = std::min(z_surface, spec_.z_top);
  for (int k = spec_.layers - 1; k >= 0; --k) {
    const double d = (k + 0.5) * dp;
    if (d < min_depth) continue;
    const double x = spec_.x_threshold + outward() * d;
    for (int j = 0;; ++j) {
      const double z = spec_.z_bed + (j + 0.5) * dp;
      if (!(z < z_max)) break;
      sites.push_back(Vec<D>(x, z));
    }
  }
  return sites;
}

template class BufferZone<2>;

}  // namespace wavebroker::sph
