#pragma once
// Open boundaries of the SPH domain (paper section 3.1, table 1; Tafuni et al., paper ref. [24];
// DualSPHysics' InOut, shared/notes/dualsphysics.md section 1): buffer zones (buffer_zone.hpp)
// filled with buffer particles on which the inlet and outlet values are imposed or extrapolated,
// the conversion of particles across the thresholds, refilling, and the mass bookkeeping.
//
// Call order (the coupled client loop, one coupling step t^n -> t^{n+1}):
//
//   OpenBoundaries<2> ob(params);                          // throws InputError
//   ob.add_zone(inlet_spec, ZoneValuesSource(values));     // kind inlet, side left
//   ob.add_zone(outlet_spec, ZoneValuesSource(values));    // kind outlet, side right
//   ob.fill(particles, t0);                                // initial buffer particles
//   Solver<2> solver(std::move(particles), cfg);
//   per coupling step:  ob.values(k).set_levels(t^n, V^n, t^{n+1}, V^{n+1});   // each zone
//     while (solver.time() < t^{n+1}):
//       solver.step();
//       solver.edit_particles([&](Particles<2>& P, double t) {
//         return ob.apply(P, t).layout_changed; });         // after every step
//     eta = measure_eta(solver.particles(), ob.gauge_positions(offset), ...);  // WG_in, WG_out
//
// apply(P, t), after each integration step, in this order (DualSPHysics' InOutComputeStep):
//   1. conversion, per particle (d = depth into a zone, W = its width, buffer_zone.hpp):
//        fluid,  0 < d <= W   -> buffer particle of that zone                  (outflow)
//        fluid,  d > W        -> removed: it skipped the zone within one step  (lost)
//        buffer, d <= 0       -> fluid; a new buffer particle at x + s W       (inflow, created)
//        buffer, d > W        -> removed: it left through the domain edge      (removed)
//      Both rules hold in every zone, so flow may reverse in a zone (paper section 3.1).
//   2. zone surface z_s [m]:  inlet  z_s = swl + eta_in(t)                      (imposed)
//                             outlet z_s = surface_elevation at x_threshold - s 2h (gauges.hpp,
//                                      the mass-threshold gauge) + surface_fit (extrapolated;
//                                      DualSPHysics' calculated zsurf, its gauge 2h inside)
//   3. buffer particles above z_s are removed (removed); replacements above z_s are not made.
//   4. the arrays are compacted and the replacements appended (Particles::for_each_field),
//      except where a particle of any kind lies within hole_radius of the replacement's site
//      (skipped): after a flow reversal inside the zone its particles are back there, and a
//      replacement on top of one would stack buffer particles (docs/decisions.md OB-15).
//   5. refill: at every lattice site of a zone below z_s (at least refill_margin from the
//      threshold) with no particle of any kind within hole_radius, a buffer particle is created
//      (created): a new row when the surface rises, a gap left by an uneven outflow.
//   6. the values of every buffer particle (table 1):
//        velocity  (u(z, t), 0): horizontal only, w = 0 (paper section 4), both zones
//        inlet     rho = hydrostatic_density(eos, g, z_s - z)                    (eq. 8 inverted)
//        outlet    rho = rho_g + grad rho_g . (x - x_g) at the ghost node x_g (eq. 14), from
//                  GhostInterpolator::density (eqs. 10-13, first order, Shepard fallback, fluid
//                  neighbours only); no fluid near x_g: hydrostatic below z_s. Counted per path.
//        p = p(rho) (eq. 8).
//
// Decisions:
// - Inactive particles above the surface are removed (as DualSPHysics with remove = true) rather
//   than kept with a flag: every kind then interacts, nothing in interaction.cpp needs a new
//   kind, and the refill recreates rows when the surface rises again. The removal is counted.
// - Motion (integrators.hpp): inlet/outlet particles move with their own (imposed) velocity,
//   x += dt v, their velocity and density are left alone by both schemes (DualSPHysics'
//   "restore data of inout particles"); they are set here, between steps. In the interaction
//   (interaction.hpp) a fluid-buffer pair is a fluid-fluid pair, as DualSPHysics' inout
//   particles interact as fluid: the fluid sees their pressure p(rho) in eq. (5), their velocity
//   in eqs. (6) and (7), their density in the delta-SPH term (9), with the fluid's viscosity and
//   no near-boundary rule; their own rates are unused (OB-17).
// - The lattice of the refill is fixed in space (buffer_zone.hpp), not moving with the buffer:
//   a moving row passes the fixed sites; a missing particle is refilled when its gap passes
//   within dp - hole_radius of a site (0.2 dp by default), so a hole is filled within
//   0.2 dp / |u| of appearing. Fixed sites need no per-row phase and do nothing in a full zone.
// - refill_margin = 1 dp: no site is refilled in the first layer next to the threshold, where the
//   fluid arrives (outlet) or the buffer leaves (inlet); a refilled particle there would stand in
//   front of arriving fluid. Replacements (one zone width behind) keep an inflowing zone full.
// - surface_fit = -0.25 dp: the mass-threshold gauge reads a still lattice surface about a quarter
//   dp above the top face at h = 2 dp (tests); the fit puts z_s on the face, half a dp from the
//   rows above and below, so a still outlet neither adds nor removes a row (DualSPHysics' zsurffit
//   default is -0.5 dp). measure_eta applies the same fit.
// - Re-entry at an inflow. A fluid particle just released by an inlet sits within u dt of the
//   threshold; pressure noise sends some back across it. Converted at once, each such particle
//   would become an extra buffer particle, cross again and get a second replacement: the zone
//   fills up without bound. Where the imposed u points into the fluid, a fluid particle therefore
//   converts only deeper than reentry_depth = 0.5 dp; closer, it stays fluid and the incoming
//   buffer pushes it out (OB-16). Where u points out of the fluid or is zero (outlets, flow
//   reversal, still water) it converts as soon as it crosses.
// - Mass: created particles get particle_mass (rho0 dp^D by default), converted ones keep theirs.
//   The bookkeeping closes exactly in particles: fluid(t) = fluid(0) + inflow - outflow - lost,
//   buffer(t) = buffer(0) - inflow + outflow + created - removed; and in kg to round-off.
// - Buffer particles belong to the zone of their kind whose threshold is nearest (zones of the
//   same kind must not overlap).
//
// Only D = 2 is instantiated (buffer_zone.hpp).

#include <cstddef>
#include <vector>

#include "sph_client/sph/boundary_values.hpp"
#include "sph_client/sph/buffer_zone.hpp"
#include "sph_client/sph/cell_list.hpp"
#include "sph_client/sph/ghost_interpolation.hpp"
#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/tait_eos.hpp"
#include "sph_client/sph/vec.hpp"

namespace wavebroker::sph {

template <int D>
struct OpenBoundaryParams {
  TaitEos eos;              ///< rho0, c0 (set), gamma: hydrostatic densities, eq. (8)
  double g = 9.81;          ///< |g| [m/s^2] > 0
  double h = 0.0;           ///< smoothing length [m] > 0 (ghost nodes, gauges)
  double dp = 0.0;          ///< particle spacing [m] > 0
  double swl = 0.0;         ///< still-water level z [m]
  double particle_mass = 0.0;  ///< mass of created particles [kg]; 0: rho0 dp^D
  Vec<D> domain_lower = Vec<D>::Zero();  ///< box of the module's cell list [m] (the solver's)
  Vec<D> domain_upper = Vec<D>::Zero();
  GhostInterpolationParams ghost;  ///< thresholds of the outlet extrapolation
  double surface_fit_dp = -0.25;    ///< added to the outlet gauge reading, in dp [-]
  double surface_gauge_h = 2.0;    ///< outlet surface gauge distance inside the fluid, in h [-]
  double hole_radius_dp = 0.8;     ///< a site is a hole with no particle this close, in dp [-]
  double refill_margin_dp = 1.0;   ///< no refill closer to the threshold, in dp [-]
  /// Where the imposed u points into the fluid, fluid converts to buffer only deeper than
  /// this, in dp [-] (see the header: re-entry at an inflow).
  double reentry_depth_dp = 0.5;
  bool refill = true;              ///< step 5 on/off (tests of the conversion rules)

  double mass() const;  ///< particle_mass or rho0 dp^D [kg]
};

/// Particles (and their mass) that crossed or were created/removed, one zone or all.
struct OpenBoundaryCounts {
  std::size_t inflow = 0;   ///< buffer -> fluid
  std::size_t outflow = 0;  ///< fluid -> buffer
  std::size_t created = 0;  ///< new buffer particles (replacements and refill)
  std::size_t removed = 0;  ///< buffer particles deleted (domain edge, above the surface)
  std::size_t lost = 0;     ///< fluid particles deleted (skipped a zone within one step)
  std::size_t skipped = 0;  ///< replacements not created: their site was occupied (no mass)
  double inflow_kg = 0.0, outflow_kg = 0.0, created_kg = 0.0, removed_kg = 0.0, lost_kg = 0.0;

  void add(const OpenBoundaryCounts& o);
};

/// How the outlet densities were obtained (GhostMethod), and surface gauge fallbacks.
struct ExtrapolationCounts {
  std::size_t first_order = 0;
  std::size_t shepard = 0;
  std::size_t none = 0;             ///< no fluid near the ghost node: hydrostatic below z_s
  std::size_t surface_fallback = 0; ///< outlet gauge found no surface: z_s = swl
  void add(const ExtrapolationCounts& o);
};

/// What one apply() did.
struct OpenBoundaryStep {
  OpenBoundaryCounts counts;               ///< all zones
  std::vector<OpenBoundaryCounts> zone;    ///< per zone
  ExtrapolationCounts extrapolation;
  std::vector<double> z_surface;           ///< z_s of each zone [m]
  bool layout_changed = false;  ///< particles added or removed (integrator state by index)
};

template <int D>
class OpenBoundaries {
 public:
  /// Throws InputError (naming the field) on h, dp, g, eos or domain box out of range.
  explicit OpenBoundaries(const OpenBoundaryParams<D>& params);

  /// Adds a zone with its boundary values; returns its index.
  std::size_t add_zone(const BufferZoneSpec& spec, ZoneValuesSource values);

  std::size_t zone_count() const { return zones_.size(); }
  const BufferZone<D>& zone(std::size_t k) const { return zones_[k]; }
  ZoneValuesSource& values(std::size_t k) { return values_[k]; }
  const OpenBoundaryParams<D>& params() const { return prm_; }

  /// Adds the initial buffer particles of every zone at time t [s]: every lattice site below
  /// the zone surface (outlets: swl, nothing to extrapolate yet) that is free (as the refill),
  /// with the values of step 6. Returns how many; not in totals() (they are the initial state).
  std::size_t fill(Particles<D>& P, double t);

  /// Steps 1-6 of the header at time t [s] (after an integration step).
  OpenBoundaryStep apply(Particles<D>& P, double t);

  /// Sums over every apply() and fill() so far.
  const OpenBoundaryCounts& totals() const { return totals_; }
  const OpenBoundaryCounts& zone_totals(std::size_t k) const { return zone_totals_[k]; }
  const ExtrapolationCounts& extrapolation_totals() const { return extrapolation_totals_; }

  /// Zone of buffer particle i (its kind, nearest threshold); zone_count() if none.
  std::size_t zone_of(const Particles<D>& P, std::size_t i) const;

  /// The outlet density at buffer position x (step 6), from the fluid in P with cells built on
  /// P.pos; z_s [m] is the fallback surface. method tells the path.
  double extrapolated_density(const Particles<D>& P, const CellList<D>& cells,
                              const BufferZone<D>& zone, const Vec<D>& x, double z_s,
                              GhostMethod& method) const;

  /// The zone surface of step 2 [m] from the fluid in P at time t [s].
  double zone_surface(const Particles<D>& P, std::size_t k, double t, bool& fallback) const;

  /// Wave-gauge positions [m]: offset [m] inside the fluid from every zone's threshold, in zone
  /// order (WG_in = x_threshold_in + offset, WG_out = x_threshold_out - offset).
  std::vector<double> gauge_positions(double offset) const;

 private:
  // A buffer particle that crossed into the fluid leaves a replacement site in its zone.
  struct Replacement {
    Vec<D> x;
    std::size_t zone;
  };
  // Step 1 over the n particles: kinds converted, drop[i] and zone_idx[i] set, sites of the
  // replacements appended; counts into out.zone.
  void convert(Particles<D>& P, const std::vector<ZoneValues>& v, std::vector<std::uint8_t>& drop,
               std::vector<std::size_t>& zone_idx, std::vector<Replacement>& replacements,
               OpenBoundaryStep& out) const;
  // Step 4: the dropped particles out of P and zone_idx; returns whether any was dropped.
  static bool compact(Particles<D>& P, const std::vector<std::uint8_t>& drop,
                      std::vector<std::size_t>& zone_idx);
  // Step 4: a buffer particle at each replacement site below its zone's surface and free.
  void add_replacements(Particles<D>& P, const std::vector<Replacement>& replacements,
                        std::vector<std::size_t>& zone_idx, OpenBoundaryStep& out) const;
  // Step 6 for every buffer particle; zone_idx[i] is i's zone (zone_count() for others).
  void set_values(Particles<D>& P, const CellList<D>& cells,
                  const std::vector<std::size_t>& zone_idx, const std::vector<ZoneValues>& v,
                  const std::vector<double>& z_s, ExtrapolationCounts& ex) const;
  // Step 5: appends buffer particles at the free sites; returns how many per zone.
  /// Whether a particle lies within hole_radius_dp dp of site: the first n_listed particles
  /// through the cell list, those added after it by hand.
  bool occupied(const Particles<D>& P, const CellList<D>& cells, std::size_t n_listed,
                const Vec<D>& site) const;
  void refill_zones(Particles<D>& P, const CellList<D>& cells, std::vector<std::size_t>& zone_idx,
                    const std::vector<double>& z_s, double min_depth_dp,
                    std::vector<OpenBoundaryCounts>& counts) const;

  OpenBoundaryParams<D> prm_;
  std::vector<BufferZone<D>> zones_;
  std::vector<ZoneValuesSource> values_;
  CellList<D> cells_;
  GhostInterpolator<D> ghost_;
  OpenBoundaryCounts totals_;
  std::vector<OpenBoundaryCounts> zone_totals_;
  ExtrapolationCounts extrapolation_totals_;
};

/// Surface elevation eta [m] relative to the still-water level params.swl at each horizontal
/// position in x [m], by surface_elevation (gauges.hpp: the kernel-summed mass threshold,
/// DualSPHysics' SWL gauge) on the vertical line between z_low and z_high [m], plus the same
/// surface_fit as the outlet surface (a still lattice then reads 0 within 0.01 dp; the bare gauge
/// reads +0.26 dp); NaN where the gauge finds no surface.
template <int D>
std::vector<double> measure_eta(const Particles<D>& P, const std::vector<double>& x,
                                const OpenBoundaryParams<D>& params, double z_low, double z_high);

extern template struct OpenBoundaryParams<2>;
extern template class OpenBoundaries<2>;
extern template std::vector<double> measure_eta<2>(const Particles<2>&, const std::vector<double>&,
                                                   const OpenBoundaryParams<2>&, double, double);

}  // namespace wavebroker::sph
