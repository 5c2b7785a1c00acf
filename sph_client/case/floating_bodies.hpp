#pragma once
// The case file's rigid bodies ("bodies", docs/case_files.md): what each one is made of and how
// heavy it is, turned into sph::RigidBodies on the particles fill_geometry made, and their output
// (body.csv: centre of mass, pitch, velocities, the fluid's force and moment).
//
// Mass. Exactly one of "mass" [kg per metre of span], "density" [kg/m^3] or "relative_density"
// [-] (of rho0, DualSPHysics' relativeweight); a density multiplies the body's lattice area,
// N dp^2 (N particles; the shape's exact area when it lies on lattice faces). Centre of mass and
// inertia: given ("centre_of_mass" [m], "inertia" [kg m^2 per m]) or those of the body's cells
// carrying equal masses (sph::mass_properties_from_cells: M (a^2 + b^2) / 12 for an a x b box on
// the lattice). "fixed": DOFs held ("x", "z", "theta"); "velocity", "omega": initial motion
// ("omega" about +y, as body.csv's pitch: see body_row). "damping": linear dampers {"x", "z",
// "theta"} (a power take-off; sph::BodySpec::damping).
//
// Prescribed motion ("motion", a piston wavemaker paddle: wave_theory/piston_wavemaker.hpp):
// {"kind": "piston", H, T, depth, order 1|2, ramp_periods} or {"kind": "piston_file", file,
// time_column, x_column, scale, time_offset}; the body then translates along x by X(t) and takes
// no mass properties; body.csv's fx is the force on the paddle.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "sph_client/case/geometry.hpp"
#include "sph_client/case/table_output.hpp"
#include "sph_client/sph/rigid_body.hpp"
#include "wave_theory/piston_wavemaker.hpp"

namespace wavebroker::sph {

struct BodyCase {
  enum class MassFrom { mass, density, relative_density };
  std::string name;
  MassFrom mass_from = MassFrom::relative_density;
  double mass_value = 0.0;          ///< kg/m, kg/m^3 or - (see mass_from)
  bool centre_given = false;
  Vec<2> centre = Vec<2>::Zero();   ///< [m]
  bool inertia_given = false;
  double inertia = 0.0;             ///< [kg m^2 / m]
  std::array<bool, 3> fixed{};      ///< x, z, theta
  Vec<2> velocity = Vec<2>::Zero(); ///< [m/s]
  double omega = 0.0;               ///< [rad/s], about +y (see body_row)
  std::array<double, 3> damping{};  ///< linear dampers on x, z [N s/m per m], theta [N m s per m]
  /// Prescribed motion (a piston paddle): x(t) = x0 + X(t); null: the body floats.
  std::shared_ptr<const waves::PistonSignal> motion;
  std::string where;                ///< "case.bodies[0]", for errors
};

/// Builds the bodies on geo.particles (their members turn into ParticleKind::body); `shapes` are
/// the bodies' shapes (GeometrySpec2::bodies). Throws InputError naming the body when its mass
/// properties are out of range. Appends a warning to `warnings` (may be null) for a body whose
/// lattice area N dp^2 differs from its shape's area by more than 1 % (faces off the lattice: a
/// density then gives a mass the user did not mean).
RigidBodies<2> make_bodies(const std::vector<BodyCase>& bodies, const std::vector<Shape2>& shapes,
                           Geometry2& geo, double dp, double rho0,
                           std::vector<std::string>* warnings = nullptr);

/// body.csv's columns and one row of body b at time t: t, x, z [m], theta_deg (pitch), u, w
/// [m/s], omega_deg_s, fx, fz [N/m] and my [N m/m] (the fluid's force and moment about the centre
/// of mass, gravity not included). Pitch, its rate and the moment are about +y of a right-handed
/// (x, y, z) with z up: positive from +z towards +x, which is anticlockwise when the x-z plane is
/// seen from +y (clockwise with x to the right and z up on a page). That is DualSPHysics'
/// convention and the measured box's (ren2015_floatingbox; docs/decisions.md WB-10), so body.csv
/// compares with the data as it is. Inside RigidBodies<2> theta is the opposite,
/// anticlockwise from +x towards +z; the case file's "omega" is about +y like this output.
std::vector<Column> body_columns();
std::vector<double> body_row(const RigidBodies<2>& bodies, std::size_t b, double t);

}  // namespace wavebroker::sph
