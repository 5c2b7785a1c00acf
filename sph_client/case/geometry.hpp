#pragma once
// Initial particles of a 2-D case from shapes: fluid regions and walls, filled on one dp lattice.
//
// Lattice (cell-centred, as sph/lattice_fill.hpp): x_ij = origin + ((i + 1/2) dp, (k + 1/2) dp).
//
// Fluid shapes (every lattice point inside becomes a fluid particle):
//   box      lower, upper                      axis-aligned rectangle
//   polygon  points [[x, z], ...] (>= 3)       simple polygon, either orientation
// Wall shapes (dynamic boundary particles, ParticleKind::wall):
//   tank     lower, upper, layers              walls of an open-top tank: `layers` lattice layers
//                                              outside the box on the left, right and bottom (the
//                                              box must lie on lattice lines)
//   box      lower, upper                      a solid block: every lattice point inside
//   polygon  points                            a solid polygon: every lattice point inside
//   line     points [[x, z], ...] (>= 2), layers, side ("left" | "right" of the direction of travel)
//                                              a polyline wall: particles spaced ~dp along each
//                                              segment, layer k at (k + 1/2) dp on `side`; the line
//                                              itself is the wall surface the fluid sees
//
// Body shapes (rigid bodies, sph/rigid_body.hpp; the case file's "bodies"):
//   box, polygon                               filled like a solid wall block, every lattice
//                                              point inside; returned as wall particles with
//                                              their indices in Geometry2::body_members, for
//                                              RigidBodies::add to turn into body particles
//
// Rules, applied in this order:
//   - wall particles closer than 0.5 dp to an earlier wall particle are dropped (polyline corners,
//     overlapping shapes); a body point that close to a wall or another body's point is an error
//     (bodies must not overlap anything);
//   - fluid points in more than one fluid shape are kept once;
//   - fluid points closer than 0.75 dp to a wall particle are dropped (inside solids; lattice-
//     aligned neighbours are exactly dp apart, so they stay), and so are fluid points on the
//     wall side of a line, across from its nearest segment (fluid under a beach);
//   - the shapes' lattice work is bounded (kMaxGeometryWork points) before anything is filled.
// Ghost offsets (Particles::ghost, for the wall pressure correction): each wall particle's mirror
// image through the nearest point of its shape's surface (the tank's inner faces, the block's or
// polygon's outline, the polyline); a ghost that lands on another wall particle (a block on the
// floor, walls meeting) has no fluid to extrapolate from and is set to zero (plain DBC there).
// Initial density: hydrostatic, rho = hydrostatic_density(eos, g, z_s - z), with z_s the top of
// the fluid in the particle's lattice column (its highest fluid particle + dp/2); a wall
// particle takes z_s of the nearest column with fluid within `wall_column_reach` columns
// (rho0 when there is none or it lies above z_s). Mass rho0 dp^2 for every particle.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/tait_eos.hpp"
#include "sph_client/sph/vec.hpp"

namespace wavebroker::sph {

/// Upper bound on the lattice points the shapes may cost together (a polygon with more than 100
/// vertices counts vertices/100 times): about 2e7 particles, far beyond a 2-D case's size,
/// and a clear error instead of exhausting memory.
inline constexpr double kMaxGeometryWork = 2e7;

struct Shape2 {
  enum class Kind { tank, box, polygon, line };
  Kind kind = Kind::box;
  Vec<2> lower = Vec<2>::Zero(), upper = Vec<2>::Zero();  ///< tank, box [m]
  std::vector<Vec<2>> points;                             ///< polygon, line [m]
  int layers = 1;                                         ///< tank, line
  bool left_side = false;                                 ///< line: layers on the left
  Vec<2> velocity = Vec<2>::Zero();                       ///< fluid shapes: initial velocity [m/s]
  std::string where;                                      ///< "geometry.walls[2]", for errors
};

struct GeometrySpec2 {
  double dp = 0.0;                        ///< [m] > 0
  Vec<2> origin = Vec<2>::Zero();         ///< lattice origin [m]
  std::vector<Shape2> fluid, walls;
  std::vector<Shape2> bodies;             ///< box or polygon, one per rigid body
  double g = 9.81;                        ///< |g| [m/s^2], for the hydrostatic density
  TaitEos eos;                            ///< rho0, B (c0 set)
  int wall_column_reach = 4;              ///< columns a wall particle looks sideways for fluid
};

struct Geometry2 {
  Particles<2> particles;  ///< fluid first, then walls, then the bodies' particles (kind wall)
  std::size_t fluid_count = 0, wall_count = 0;
  std::size_t body_count = 0;                      ///< particles of all bodies together
  std::vector<std::vector<std::size_t>> body_members;  ///< per body shape: particle indices
  std::size_t fluid_dropped_near_walls = 0;  ///< near a wall particle or behind a line
  std::size_t walls_dropped_as_duplicates = 0;
  std::size_t ghosts_inside_walls = 0;       ///< wall particles left without a ghost node
  Vec<2> lower = Vec<2>::Zero(), upper = Vec<2>::Zero();  ///< bounding box of all particles [m]
};

/// Fills the shapes. Throws InputError naming the shape ("geometry.walls[1].points: ...") when a
/// shape is malformed (box with upper <= lower, polygon with < 3 points, line with < 2 points
/// or a zero-length segment, layers < 1, tank not on lattice lines) or no fluid particle results.
Geometry2 fill_geometry(const GeometrySpec2& spec);

/// Point-in-polygon by the even-odd rule (points on an edge count as inside or outside
/// consistently for a lattice), and the nearest point on a closed polygon's outline / an open
/// polyline. Exposed for tests.
bool inside_polygon(const std::vector<Vec<2>>& poly, const Vec<2>& x);
Vec<2> nearest_on_polyline(const std::vector<Vec<2>>& pts, bool closed, const Vec<2>& x);

}  // namespace wavebroker::sph
