#pragma once
// Measurements on the particles, for gauges and diagnostics. Each is a plain function of the
// particle state; they scan the particles (O(N)), which is cheap at output rate, and need no
// cell list, so they can be called on any state at any time.
//
//   surface_elevation  free-surface level z on a vertical line, by the kernel-summed mass
//                      threshold (DualSPHysics' SWL gauge, shared/notes/dualsphysics.md sec. 1):
//                        M(z) = sum_b m_b W(|x - x_b|) V_b  over fluid b,  x = (x_line, z),
//                      (M = m inside a fluid of equal masses m: the kernel's filled fraction
//                      times m), the surface is where M first drops below mass_limit * m_fluid
//                      going up,
//                      after having been above it (so a gauge line that starts inside a wall,
//                      where the sum is truncated, still finds the surface; droplets higher up
//                      are ignored), interpolated linearly between samples 0.1 dp apart;
//                      mass_limit = 0.4 in 2-D, 0.5 in 3-D (DualSPHysics, JDsGaugeSystem.cpp).
//   point_sample       Shepard interpolation of pressure and velocity at a point:
//                        f(x) = sum_b f_b W V_b / sum_b W V_b,  V_b = m_b / rho_b,  b fluid,
//                      p_b from the current density by eq. (8); NaN when no fluid within 2h.
//   fluid_front        largest horizontal coordinate (axis 0) of the fluid, optionally only
//                      below a height (the surge front of a dam break).
//   energy_budget      kinetic, potential and elastic (compressional) energy and mass of the
//                      fluid; see EnergyBudget.

#include <limits>

#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/tait_eos.hpp"
#include "sph_client/sph/vec.hpp"

namespace wavebroker::sph {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The free-surface level [m] on the vertical line through `at` (its vertical coordinate is
/// ignored), searched between z_low and z_high [m], with smoothing length h and spacing dp [m];
/// m_fluid [kg] is the reference particle mass, mass_limit [-] the threshold fraction (<= 0:
/// the dimension's default). NaN when the summed mass never reaches the threshold on the line.
template <int D>
double surface_elevation(const Particles<D>& P, const Vec<D>& at, double z_low, double z_high,
                         double h, double dp, double m_fluid, double mass_limit = 0.0);

template <int D>
struct PointSample {
  double p = kNaN;                            ///< pressure [Pa]
  Vec<D> v = Vec<D>::Constant(kNaN);          ///< velocity [m/s]
  double kernel_sum = 0.0;                    ///< sum_b W V_b [-]: 1 inside the fluid
};

/// Shepard-interpolated pressure and velocity at x (fluid particles within 2h).
template <int D>
PointSample<D> point_sample(const Particles<D>& P, const TaitEos& eos, double h, const Vec<D>& x);

/// Largest axis-0 coordinate of a fluid particle whose vertical coordinate is below z_max [m]
/// (+inf: every fluid particle); NaN when there is none. Non-finite positions are skipped.
template <int D>
double fluid_front(const Particles<D>& P,
                   double z_max = std::numeric_limits<double>::infinity());

/// Energy and mass of the fluid particles (per metre of span in 2-D). With the elastic energy of
/// the Tait fluid, E = kinetic + potential + elastic is what the inviscid SPH equations conserve
/// (Monaghan 1992, sec. 3.3: the pressure work m p/rho^2 drho/dt goes into e_a). Fixed dynamic
/// boundary particles store energy too: a fluid particle pushing into a wall compresses the wall
/// particle (its density follows eq. 7), and that work is the walls' elastic energy, so E counts
/// it (wall_elastic). The artificial viscosity only removes energy, flooring wall densities at
/// rho0 only lowers e, so in a closed tank E can only decay up to time-integration error, and
/// the loss is what was dissipated; delta-SPH changes rho outside the continuity equation and
/// its energy effect is measured, not assumed.
///   kinetic   sum m |v|^2 / 2                                                  [J]
///   potential sum m g_vec . (x_ref - x) = sum m |g| (z - z_ref), z_ref = 0           [J]
///   elastic   sum m e(rho),  e(rho) = int_rho0^rho p(r)/r^2 dr
///             = B/(gamma - 1) (rho^(gamma-1)/rho0^gamma - 1/rho0) + B (1/rho - 1/rho0)  [J]
///   wall_elastic  the same sum over the boundary particles                              [J]
///   mass      sum m [kg];  volume sum m/rho [m^D]  (fluid only)
struct EnergyBudget {
  double kinetic = 0.0, potential = 0.0, elastic = 0.0, wall_elastic = 0.0;
  double mass = 0.0, volume = 0.0;
  double total() const { return kinetic + potential + elastic + wall_elastic; }
};
template <int D>
EnergyBudget energy_budget(const Particles<D>& P, const TaitEos& eos, const Vec<D>& gravity);

/// Elastic energy per unit mass e(rho) of the Tait fluid [J/kg] (above); 0 at rho0, >= 0.
double tait_elastic_energy(const TaitEos& eos, double rho);

extern template double surface_elevation<2>(const Particles<2>&, const Vec<2>&, double, double,
                                            double, double, double, double);
extern template double surface_elevation<3>(const Particles<3>&, const Vec<3>&, double, double,
                                            double, double, double, double);
extern template PointSample<2> point_sample<2>(const Particles<2>&, const TaitEos&, double,
                                               const Vec<2>&);
extern template PointSample<3> point_sample<3>(const Particles<3>&, const TaitEos&, double,
                                               const Vec<3>&);
extern template double fluid_front<2>(const Particles<2>&, double);
extern template double fluid_front<3>(const Particles<3>&, double);
extern template EnergyBudget energy_budget<2>(const Particles<2>&, const TaitEos&, const Vec<2>&);
extern template EnergyBudget energy_budget<3>(const Particles<3>&, const TaitEos&, const Vec<3>&);

}  // namespace wavebroker::sph
