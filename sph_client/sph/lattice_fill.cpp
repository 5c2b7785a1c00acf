#include "sph_client/sph/lattice_fill.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "common/input_error.hpp"

namespace wavebroker::sph {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("tank." + what);
}

}  // namespace

int wall_layers_for(double h, double dp) {
  require(h > 0.0 && std::isfinite(h), "h: expected a positive number");
  require(dp > 0.0 && std::isfinite(dp), "dp: expected a positive number");
  return static_cast<int>(std::ceil(2.0 * h / dp - 1e-9));
}

template <int D>
TankFill<D> fill_tank(const TankSpec<D>& spec) {
  constexpr int kZ = D - 1;
  const double dp = spec.dp;
  require(dp > 0.0 && std::isfinite(dp), "dp: expected a positive number [m]");
  require(spec.layers >= 1, "layers: expected at least 1");
  require(spec.g > 0.0 && std::isfinite(spec.g), "g: expected a positive number [m/s^2]");
  require(spec.eos.rho0 > 0.0 && spec.eos.c0 > 0.0 && spec.eos.gamma > 0.0,
          "eos: expected rho0, c0 and gamma > 0");

  std::array<long, D> n{};
  for (int d = 0; d < D; ++d) {
    const double len = spec.upper[d] - spec.lower[d];
    require(std::isfinite(len) && len > 0.0,
            "upper: expected upper > lower along axis " + std::to_string(d));
    const double cells = len / dp;
    n[d] = std::lround(cells);
    require(n[d] >= 1 && std::abs(cells - static_cast<double>(n[d])) <= 1e-6 * cells,
            "dp: the box length along axis " + std::to_string(d) +
                " must be a whole number of dp");
  }
  require(spec.water_level > spec.lower[kZ] && spec.water_level <= spec.upper[kZ],
          "water_level: expected lower.z < water_level <= upper.z");

  const long L = spec.layers;
  const double mass = spec.eos.rho0 * std::pow(dp, D);

  TankFill<D> out;
  Particles<D> walls;
  // Odometer over the lattice indices i_d in [-L, n_d + L) sideways and [-L, n_z) vertically.
  std::array<long, D> i{};
  for (int d = 0; d < D; ++d) i[d] = -L;
  const auto end_of = [&](int d) { return d == kZ ? n[d] : n[d] + L; };
  for (;;) {
    Vec<D> x;
    bool inside = true;
    for (int d = 0; d < D; ++d) {
      x[d] = spec.lower[d] + (static_cast<double>(i[d]) + 0.5) * dp;
      inside = inside && i[d] >= 0 && i[d] < n[d];
    }
    const double depth = spec.water_level - x[kZ];
    const double rho = depth > 0.0 ? hydrostatic_density(spec.eos, spec.g, depth) : spec.eos.rho0;
    if (inside) {
      if (depth > 0.0) out.particles.add(x, Vec<D>::Zero(), rho, mass, ParticleKind::fluid);
    } else {
      // Ghost node: the mirror image through the nearest point of the tank's inner faces (the
      // box clamped, open at the top); a corner particle mirrors through the corner.
      Vec<D> nearest = x;
      for (int d = 0; d < D; ++d) {
        nearest[d] = std::max(nearest[d], spec.lower[d]);
        if (d != kZ) nearest[d] = std::min(nearest[d], spec.upper[d]);
      }
      walls.add(x, Vec<D>::Zero(), rho, mass, ParticleKind::wall, 2.0 * (nearest - x));
    }
    int d = kZ;
    for (; d >= 0; --d) {
      if (++i[d] < end_of(d)) break;
      i[d] = -L;
    }
    if (d < 0) break;
  }
  out.fluid_count = out.particles.size();
  out.wall_count = walls.size();
  for (std::size_t k = 0; k < walls.size(); ++k) {
    out.particles.add(walls.pos[k], walls.vel[k], walls.rho[k], walls.mass[k], walls.kind[k],
                      walls.ghost[k]);
  }
  out.wall_lower = spec.lower - Vec<D>::Constant(static_cast<double>(L) * dp);
  out.wall_upper = spec.upper + Vec<D>::Constant(static_cast<double>(L) * dp);
  out.wall_upper[kZ] = spec.upper[kZ];
  return out;
}

template TankFill<2> fill_tank<2>(const TankSpec<2>&);
template TankFill<3> fill_tank<3>(const TankSpec<3>&);

}  // namespace wavebroker::sph
