#include "sph_client/case/floating_bodies.hpp"

#include <cmath>
#include <cstdio>

#include "common/input_error.hpp"

namespace wavebroker::sph {

namespace {
constexpr double kDeg = 180.0 / 3.14159265358979323846;

// The area a body shape encloses [m^2] (box or polygon, shoelace formula).
double shape_area(const Shape2& s) {
  if (s.kind == Shape2::Kind::box) return (s.upper[0] - s.lower[0]) * (s.upper[1] - s.lower[1]);
  double twice = 0.0;
  for (std::size_t i = 0, j = s.points.size() - 1; i < s.points.size(); j = i++) {
    twice += s.points[j][0] * s.points[i][1] - s.points[i][0] * s.points[j][1];
  }
  return 0.5 * std::abs(twice);
}
}  // namespace

RigidBodies<2> make_bodies(const std::vector<BodyCase>& bodies, const std::vector<Shape2>& shapes,
                           Geometry2& geo, double dp, double rho0,
                           std::vector<std::string>* warnings) {
  RigidBodies<2> out;
  if (bodies.size() != geo.body_members.size() || bodies.size() != shapes.size()) {
    throw InputError("case.bodies: " + std::to_string(bodies.size()) + " bodies but " +
                     std::to_string(geo.body_members.size()) + " body shapes were filled");
  }
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const BodyCase& c = bodies[b];
    const std::vector<std::size_t>& members = geo.body_members[b];
    const double area = static_cast<double>(members.size()) * dp * dp;
    const double exact = shape_area(shapes[b]);
    if (warnings && !(std::abs(area / exact - 1.0) <= 0.01)) {
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "%s: the body's %zu particles cover %.6g m^2, its shape %.6g m^2 (%+.1f %%): "
                    "its faces are off the dp lattice; a density gives the mass of the particles' "
                    "area",
                    c.where.c_str(), members.size(), area, exact, 100.0 * (area / exact - 1.0));
      warnings->push_back(buf);
    }
    BodySpec<2> s;
    s.name = c.name;
    if (c.motion) {
      std::vector<Vec<2>> x;
      for (std::size_t i : members) x.push_back(geo.particles.pos[i]);
      Vec<2> centre = Vec<2>::Zero();
      for (const auto& p : x) centre += p;
      s.centre = centre / static_cast<double>(x.size());
      s.driven = [m = c.motion](double t, Vec<2>& d, Vec<2>& v) {
        d = Vec<2>(m->displacement(t), 0.0);
        v = Vec<2>(m->velocity(t), 0.0);
      };
      try {
        out.add(s, geo.particles, members);
      } catch (const InputError& e) {
        throw InputError(c.where + ": " + e.what());
      }
      continue;
    }
    switch (c.mass_from) {
      case BodyCase::MassFrom::mass: s.mass = c.mass_value; break;
      case BodyCase::MassFrom::density: s.mass = c.mass_value * area; break;
      case BodyCase::MassFrom::relative_density: s.mass = c.mass_value * rho0 * area; break;
    }
    std::vector<Vec<2>> x;
    x.reserve(members.size());
    for (std::size_t i : members) x.push_back(geo.particles.pos[i]);
    try {
      mass_properties_from_cells<2>(x, dp, s.mass, s.centre, s.inertia);
    } catch (const InputError& e) {
      throw InputError(c.where + ": " + e.what());
    }
    if (c.centre_given) s.centre = c.centre;
    if (c.inertia_given) s.inertia(0, 0) = c.inertia;
    s.fixed = c.fixed;
    s.velocity = c.velocity;
    s.omega(0) = -c.omega;  // about +y in the case file, anticlockwise from +x inside
    s.damping = Vec<2>(c.damping[0], c.damping[1]);
    s.angular_damping(0) = c.damping[2];  // a damper does not care about the sign convention
    try {
      out.add(s, geo.particles, members);
    } catch (const InputError& e) {
      throw InputError(c.where + ": " + e.what());
    }
  }
  return out;
}

std::vector<Column> body_columns() {
  return {{"t", "s"},     {"x", "m"},     {"z", "m"},         {"theta_deg", "deg"},
          {"u", "m/s"},   {"w", "m/s"},   {"omega_deg_s", "deg/s"}, {"fx", "N/m"},
          {"fz", "N/m"},  {"my", "N m/m"}};
}

std::vector<double> body_row(const RigidBodies<2>& bodies, std::size_t b, double t) {
  const BodyState<2>& s = bodies.state(b);
  // About +y: the opposite of RigidBodies' anticlockwise-from-+x (see the header).
  return {t, s.centre[0], s.centre[1], -s.theta * kDeg, s.velocity[0], s.velocity[1],
          -s.omega[0] * kDeg, s.force[0], s.force[1], -s.moment[0]};
}

}  // namespace wavebroker::sph
