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
  inlet = 2,   ///< open-boundary buffer particle at the inlet (later issue)
  outlet = 3,  ///< open-boundary buffer particle at the outlet (later issue)
  body = 4,    ///< part of a floating body (later issue)
};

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

  std::size_t size() const { return pos.size(); }

  void add(const Vec<D>& x, const Vec<D>& v, double density, double m, ParticleKind k,
           const Vec<D>& ghost_offset = Vec<D>::Zero()) {
    pos.push_back(x);
    vel.push_back(v);
    rho.push_back(density);
    p.push_back(0.0);
    mass.push_back(m);
    kind.push_back(k);
    ghost.push_back(ghost_offset);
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
  }
};

/// Time derivatives the interaction loop produces for every particle.
template <int D>
struct Rates {
  std::vector<Vec<D>> acc;   ///< dv/dt [m/s^2], gravity included
  std::vector<double> drho;  ///< drho/dt [kg/(m^3 s)]
  double max_visc = 0.0;     ///< max over particles of the viscous dt term (Monaghan & Kos) [1/s]

  void resize(std::size_t n) {
    acc.assign(n, Vec<D>::Zero());
    drho.assign(n, 0.0);
    max_visc = 0.0;
  }
};

}  // namespace wavebroker::sph
