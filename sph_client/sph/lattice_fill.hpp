#pragma once
// Initial particles of a closed tank: an axis-aligned box filled with fluid on a dp lattice up to
// the still-water level, with dynamic boundary particles (DBC, ParticleKind::wall) in `layers`
// layers outside the box on the bottom and on every side (2-D: left, right, bottom; 3-D: also
// front and back). The top stays open. The vertical axis is the last coordinate (z), gravity
// points along -z.
//
// Lattice (cell-centred): x_i = lower + (i + 1/2) dp along every axis, i = 0 .. n-1 inside the
// box, n = (upper - lower)/dp (which must be an integer, to 1e-6), and i = -layers .. -1,
// n .. n + layers - 1 in the wall layers; so the first wall layer sits dp/2 outside the box face
// and the fluid fills the box face to face, with the same spacing dp across the fluid-wall gap.
//
// Fluid: every interior lattice point with z < water_level; mass m = rho0 dp^D [kg] and the
// hydrostatic density rho = hydrostatic_density(eos, g, water_level - z) (paper eq. 8 inverted
// at p = rho0 g (h - z)), so the equation of state starts at the hydrostatic pressure.
// Walls: mass rho0 dp^D too and the same hydrostatic density at their own depth (rho0 above the
// still water), as DualSPHysics initialises DBC particles. Each wall particle's ghost offset
// (Particles::ghost) points to its mirror image through the nearest point of the inner faces.
//
// How many layers: a fluid particle interacts within 2h, so ceil(2h/dp) layers give it a full
// kernel support against the wall (wall_layers_for below); DualSPHysics cases use about that.

#include <cstddef>

#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/tait_eos.hpp"
#include "sph_client/sph/vec.hpp"

namespace wavebroker::sph {

template <int D>
struct TankSpec {
  double dp = 0.0;                 ///< particle spacing [m] > 0
  Vec<D> lower = Vec<D>::Zero();   ///< inner corner of the tank (fluid side of the walls) [m]
  Vec<D> upper = Vec<D>::Zero();   ///< opposite inner corner; its z is the top of the side walls [m]
  double water_level = 0.0;        ///< still-water level z [m], lower.z < level <= upper.z
  int layers = 3;                  ///< wall layers >= 1
  double g = 9.81;                 ///< |g| [m/s^2] > 0, for the hydrostatic density
  TaitEos eos;                     ///< rho0 and B for the hydrostatic density (c0 must be set)
};

template <int D>
struct TankFill {
  Particles<D> particles;     ///< fluid first, then walls
  std::size_t fluid_count = 0;
  std::size_t wall_count = 0;
  Vec<D> wall_lower;          ///< lower corner of the walls' outer faces, lower - layers dp [m]
  Vec<D> wall_upper;          ///< upper corner: upper + layers dp sideways, upper.z on top [m]
};

/// The particles of the tank described by spec. Throws InputError naming the field when dp, the
/// box, the water level, layers, g or eos are out of range, or the box is not a whole number of
/// dp along some axis.
template <int D>
TankFill<D> fill_tank(const TankSpec<D>& spec);

/// ceil(2h/dp) (within 1e-9): the wall layers that give a full kernel support (2h) to a fluid
/// particle next to the wall; h, dp [m] > 0.
int wall_layers_for(double h, double dp);

extern template TankFill<2> fill_tank<2>(const TankSpec<2>&);
extern template TankFill<3> fill_tank<3>(const TankSpec<3>&);

}  // namespace wavebroker::sph
