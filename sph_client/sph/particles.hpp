#pragma once
// Particle storage of the SPH core: structure of arrays, one named vector per field (STYLE.md
// habit 4), so a misspelt field fails to compile and each loop streams only what it uses.
// All vectors always have size(); reorder() applies a cell-list order to every field at once.

#include <cstdint>
#include <vector>

#include "sph_client/sph/vec.hpp"

namespace wavebroker::sph {

enum class ParticleKind : std::uint8_t {
  fluid = 0,   ///< moves with the flow
  wall = 1,    ///< dynamic boundary particle: density evolves, position fixed or prescribed
  inlet = 2,   ///< open-boundary buffer particle at the inlet (open_boundary.hpp)
  outlet = 3,  ///< open-boundary buffer particle at the outlet
  body = 4,    ///< part of a rigid body (rigid_body.hpp): moved with it, feels the fluid's force
};

/// An open-boundary buffer particle (open_boundary.hpp): inlet or outlet.
inline bool is_buffer(ParticleKind k) { return k == ParticleKind::inlet || k == ParticleKind::outlet; }

template <int D>
struct Particles {
  std::vector<Vec<D>> pos;  ///< position [m]
  std::vector<Vec<D>> vel;  ///< velocity [m/s]
  std::vector<double> rho;  ///< density [kg/m^3]
  std::vector<double> p;    ///< pressure [Pa], from rho by the equation of state
  std::vector<double> mass; ///< mass [kg]
  std::vector<ParticleKind> kind;
  /// Boundary particles: the vector from the particle to its ghost node, its mirror image across
  /// the wall surface into the fluid (twice the distance to the surface along its normal, like
  /// DualSPHysics' boundnor); the wall pressure correction (paper section 3.2) extrapolates the
  /// fluid's density from there. Zero for fluid particles and for walls without a correction [m].
  std::vector<Vec<D>> ghost;
  /// Body particles: their index in RigidBodies' member table (rigid_body.hpp), which keeps their
  /// body and body-frame offsets; it travels with the particle through reordering. 0 otherwise.
  std::vector<std::uint32_t> tag;

  std::size_t size() const { return pos.size(); }

  void add(const Vec<D>& x, const Vec<D>& v, double density, double m, ParticleKind k,
           const Vec<D>& ghost_offset = Vec<D>::Zero(), std::uint32_t tag_value = 0) {
    pos.push_back(x);
    vel.push_back(v);
    rho.push_back(density);
    p.push_back(0.0);
    mass.push_back(m);
    kind.push_back(k);
    ghost.push_back(ghost_offset);
    tag.push_back(tag_value);
  }

  /// Calls f(field) for every per-particle vector: what reordering and resizing go through.
  template <class F>
  void for_each_field(F&& f) {
    f(pos);
    f(vel);
    f(rho);
    f(p);
    f(mass);
    f(kind);
    f(ghost);
    f(tag);
  }
};

/// Time derivatives the interaction loop produces for every particle.
template <int D>
struct Rates {
  /// dv/dt [m/s^2]: fluid with gravity; body particles the fluid's force on them per unit
  /// particle mass, without gravity (rigid_body.hpp sums it); 0 for other boundary particles.
  std::vector<Vec<D>> acc;
  std::vector<double> drho;  ///< drho/dt [kg/(m^3 s)]
  double max_visc = 0.0;     ///< max over particles of the viscous dt term (Monaghan & Kos) [1/s]
  /// Only with InteractionParams::concentration (particle shifting, particle_shifting.hpp), else
  /// empty: grad C = sum_b V_b nabla_a W_ab [1/m] and div r = sum_b V_b r_ba . nabla_a W_ab [-]
  /// over every neighbour of any kind, for every particle.
  std::vector<Vec<D>> grad_c;
  std::vector<double> div_r;

  void resize(std::size_t n) {
    acc.assign(n, Vec<D>::Zero());
    drho.assign(n, 0.0);
    max_visc = 0.0;
  }
};

}  // namespace wavebroker::sph
