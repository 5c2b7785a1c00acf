#pragma once
// Geometry of one open-boundary buffer zone (paper section 3.1, fig. 1; DualSPHysics' InOut zone,
// shared/notes/dualsphysics.md section 1): the vertical threshold line x = x_threshold that
// separates the fluid from the buffer, the side the buffer lies on, and n_l layers of buffer
// particles on the fluid's lattice between the threshold and the domain edge. Pure geometry:
// what the zone imposes and how particles change kind is open_boundary.hpp.
//
// Axes: x is axis 0 (normal to the threshold), z the last axis (vertical). The outward sign s is
// -1 for a zone on the left (an inlet: buffer at x < x_threshold, the fluid to the right) and +1
// on the right (an outlet, mirrored). With W = n_l dp the zone width:
//
//   d(x)        = s (x - x_threshold)       depth into the zone [m] (DualSPHysics: -displane)
//   d <= 0        fluid side of the threshold
//   0 < d <= W    inside the zone (buffer particles live here)
//   d > W         beyond the zone's outer end, the domain edge
//   replacement   x + s W e_x               where a buffer particle that crossed into the fluid
//                                           is replaced (one zone width behind it)
//   ghost node    x - 2 d s e_x             the mirror image across the threshold, in the fluid
//   lattice       x_k = x_threshold + s (k + 1/2) dp, k = 0 .. n_l - 1,
//                 z_j = z_bed + (j + 1/2) dp, z_j < z_top
//                 cell-centred like lattice_fill.hpp: with the fluid filled on x_i = lower +
//                 (i + 1/2) dp and x_threshold on a lattice face, buffer and fluid are one lattice.
//
// Only D = 2 is instantiated (the lattice spans x and z; a 3-D zone would add the lateral axis).

#include <cstddef>
#include <vector>

#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/vec.hpp"

namespace wavebroker::sph {

struct BufferZoneSpec {
  enum class Side { left, right };
  /// inlet: u and eta imposed, hydrostatic density; outlet: u imposed, eta and density
  /// extrapolated (paper table 1). The buffer particles carry this kind.
  ParticleKind kind = ParticleKind::inlet;
  Side side = Side::left;   ///< left: buffer at x < x_threshold
  double x_threshold = 0.0; ///< [m]
  int layers = 8;           ///< n_l >= 1 (paper section 4: 8; DualSPHysics asks for >= 5)
  double dp = 0.0;          ///< particle spacing [m] > 0
  double z_bed = 0.0;       ///< bed level [m]: the lowest row sits at z_bed + dp/2
  double z_top = 0.0;       ///< top of the domain [m] > z_bed: rows below it only
};

template <int D>
class BufferZone {
 public:
  /// Throws InputError (naming the field) when kind is not inlet/outlet, layers < 1, dp <= 0,
  /// z_top <= z_bed or a value is not finite.
  explicit BufferZone(const BufferZoneSpec& spec);

  const BufferZoneSpec& spec() const { return spec_; }
  ParticleKind kind() const { return spec_.kind; }
  bool is_inlet() const { return spec_.kind == ParticleKind::inlet; }
  /// s: -1 on the left, +1 on the right.
  double outward() const { return spec_.side == BufferZoneSpec::Side::left ? -1.0 : 1.0; }
  /// W = n_l dp [m].
  double width() const { return spec_.layers * spec_.dp; }

  /// d(x) [m] (see the header).
  double depth(const Vec<D>& x) const { return outward() * (x[0] - spec_.x_threshold); }
  bool inside(const Vec<D>& x) const {
    const double d = depth(x);
    return d > 0.0 && d <= width();
  }
  bool beyond_outer_end(const Vec<D>& x) const { return depth(x) > width(); }
  bool on_fluid_side(const Vec<D>& x) const { return !(depth(x) > 0.0); }

  /// x + s W e_x [m].
  Vec<D> replacement(const Vec<D>& x) const;
  /// x - 2 d(x) s e_x [m].
  Vec<D> ghost_node(const Vec<D>& x) const;
  /// The horizontal position `distance` [m] inside the fluid from the threshold [m].
  double x_into_fluid(double distance) const {
    return spec_.x_threshold - outward() * distance;
  }

  /// Lattice sites of the zone with z < z_surface [m] and d >= min_depth [m], column by column
  /// from the outer end.
  std::vector<Vec<D>> lattice_sites(double z_surface, double min_depth = 0.0) const;

 private:
  BufferZoneSpec spec_;
};

extern template class BufferZone<2>;

}  // namespace wavebroker::sph
