#include "sph_client/sph/open_boundary.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "common/input_error.hpp"
#include "sph_client/sph/gauges.hpp"

namespace wavebroker::sph {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("open_boundary." + what);
}

template <int D>
const OpenBoundaryParams<D>& validated(const OpenBoundaryParams<D>& p) {
  require(p.h > 0.0 && std::isfinite(p.h), "h: expected a positive number [m]");
  require(p.dp > 0.0 && std::isfinite(p.dp), "dp: expected a positive number [m]");
  require(p.g > 0.0 && std::isfinite(p.g), "g: expected a positive number [m/s^2]");
  require(p.eos.rho0 > 0.0 && p.eos.c0 > 0.0 && p.eos.gamma > 0.0,
          "eos: expected rho0, c0 and gamma > 0");
  require(std::isfinite(p.swl), "swl: expected a finite number [m]");
  require(p.particle_mass >= 0.0, "particle_mass: expected >= 0 [kg] (0: rho0 dp^D)");
  require(p.hole_radius_dp > 0.0 && p.hole_radius_dp < 1.0,
          "hole_radius_dp: expected a number in (0, 1)");
  require(p.refill_margin_dp >= 0.0, "refill_margin_dp: expected >= 0");
  require(p.reentry_depth_dp >= 0.0, "reentry_depth_dp: expected >= 0");
  require(p.surface_gauge_h > 0.0, "surface_gauge_h: expected a positive number");
  return p;
}

// Vertical velocity is not imposed (paper section 4): v = (u, 0, ..).
template <int D>
Vec<D> horizontal(double u) {
  Vec<D> v = Vec<D>::Zero();
  v[0] = u;
  return v;
}

}  // namespace

template <int D>
double OpenBoundaryParams<D>::mass() const {
  return particle_mass > 0.0 ? particle_mass : eos.rho0 * std::pow(dp, D);
}

void OpenBoundaryCounts::add(const OpenBoundaryCounts& o) {
  inflow += o.inflow;
  outflow += o.outflow;
  created += o.created;
  removed += o.removed;
  lost += o.lost;
  skipped += o.skipped;
  inflow_kg += o.inflow_kg;
  outflow_kg += o.outflow_kg;
  created_kg += o.created_kg;
  removed_kg += o.removed_kg;
  lost_kg += o.lost_kg;
}

void ExtrapolationCounts::add(const ExtrapolationCounts& o) {
  first_order += o.first_order;
  shepard += o.shepard;
  none += o.none;
  surface_fallback += o.surface_fallback;
}

template <int D>
OpenBoundaries<D>::OpenBoundaries(const OpenBoundaryParams<D>& params)
    : prm_(validated(params)),
      cells_(2.0 * prm_.h, prm_.domain_lower, prm_.domain_upper),
      ghost_(prm_.h, prm_.ghost) {}

template <int D>
std::size_t OpenBoundaries<D>::add_zone(const BufferZoneSpec& spec, ZoneValuesSource values) {
  BufferZone<D> z(spec);
  require(std::abs(spec.dp - prm_.dp) <= 1e-12 * prm_.dp,
          "zone.dp: expected the particle spacing dp of the open boundaries");
  for (const auto& other : zones_) {
    if (other.kind() != spec.kind) continue;
    const double gap = std::abs(other.spec().x_threshold - spec.x_threshold);
    require(gap > other.width() + z.width(),
            "zone.x_threshold: zones of the same kind must not overlap");
  }
  zones_.push_back(z);
  values_.push_back(std::move(values));
  zone_totals_.emplace_back();
  return zones_.size() - 1;
}

template <int D>
std::size_t OpenBoundaries<D>::zone_of(const Particles<D>& P, std::size_t i) const {
  std::size_t best = zones_.size();
  double best_dist = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < zones_.size(); ++k) {
    if (zones_[k].kind() != P.kind[i]) continue;
    const double dist = std::abs(P.pos[i][0] - zones_[k].spec().x_threshold);
    if (dist < best_dist) {
      best_dist = dist;
      best = k;
    }
  }
  return best;
}

template <int D>
double OpenBoundaries<D>::zone_surface(const Particles<D>& P, std::size_t k, double t,
                                       bool& fallback) const {
  fallback = false;
  const BufferZone<D>& z = zones_[k];
  if (z.is_inlet()) return prm_.swl + values_[k].at(t).eta;
  Vec<D> at = Vec<D>::Zero();
  at[0] = z.x_into_fluid(prm_.surface_gauge_h * prm_.h);
  const double level = surface_elevation<D>(P, at, z.spec().z_bed, z.spec().z_top, prm_.h,
                                            prm_.dp, prm_.mass());
  if (!std::isfinite(level)) {
    fallback = true;
    return prm_.swl;
  }
  return level + prm_.surface_fit_dp * prm_.dp;
}

template <int D>
double OpenBoundaries<D>::extrapolated_density(const Particles<D>& P, const CellList<D>& cells,
                                               const BufferZone<D>& zone, const Vec<D>& x,
                                               double z_s, GhostMethod& method) const {
  const GhostSample<D, 1> s = ghost_.density(P, cells, zone.ghost_node(x));
  method = s.method;
  if (s.method == GhostMethod::none) {
    return hydrostatic_density(prm_.eos, prm_.g, std::max(0.0, z_s - x[D - 1]));
  }
  return s.extrapolate(x);  // eq. (14); the Shepard value for shepard (gradient 0)
}

template <int D>
void OpenBoundaries<D>::set_values(Particles<D>& P, const CellList<D>& cells,
                                   const std::vector<std::size_t>& zone_idx,
                                   const std::vector<ZoneValues>& v,
                                   const std::vector<double>& z_s,
                                   ExtrapolationCounts& ex) const {
  assert(zone_idx.size() == P.size());
  for (std::size_t i = 0; i < P.size(); ++i) {
    const std::size_t k = zone_idx[i];
    if (k >= zones_.size()) continue;
    const BufferZone<D>& z = zones_[k];
    const double zi = P.pos[i][D - 1];
    P.vel[i] = horizontal<D>(v[k].u.at(zi));
    if (z.is_inlet()) {
      P.rho[i] = hydrostatic_density(prm_.eos, prm_.g, std::max(0.0, z_s[k] - zi));
    } else {
      GhostMethod m;
      P.rho[i] = extrapolated_density(P, cells, z, P.pos[i], z_s[k], m);
      if (m == GhostMethod::first_order) {
        ++ex.first_order;
      } else if (m == GhostMethod::shepard) {
        ++ex.shepard;
      } else {
        ++ex.none;
      }
    }
    P.p[i] = prm_.eos.pressure(P.rho[i]);
  }
}

template <int D>
bool OpenBoundaries<D>::occupied(const Particles<D>& P, const CellList<D>& cells,
                                 std::size_t n_listed, const Vec<D>& site) const {
  const double r_hole = prm_.hole_radius_dp * prm_.dp;
  bool found = false;
  cells.for_each_near(site, r_hole, [&](std::size_t, const Vec<D>&, double) { found = true; });
  for (std::size_t j = n_listed; j < P.size() && !found; ++j) {
    found = (P.pos[j] - site).squaredNorm() < r_hole * r_hole;
  }
  return found;
}

template <int D>
void OpenBoundaries<D>::refill_zones(Particles<D>& P, const CellList<D>& cells,
                                     std::vector<std::size_t>& zone_idx,
                                     const std::vector<double>& z_s, double min_depth_dp,
                                     std::vector<OpenBoundaryCounts>& counts) const {
  const double m = prm_.mass();
  const std::size_t n_listed = cells.size();  // the particles the cell list knows
  for (std::size_t k = 0; k < zones_.size(); ++k) {
    const BufferZone<D>& z = zones_[k];
    for (const Vec<D>& site : z.lattice_sites(z_s[k], min_depth_dp * prm_.dp)) {
      if (occupied(P, cells, n_listed, site)) continue;
      P.add(site, Vec<D>::Zero(), prm_.eos.rho0, m, z.kind());
      zone_idx.push_back(k);
      ++counts[k].created;
      counts[k].created_kg += m;
    }
  }
}

template <int D>
std::size_t OpenBoundaries<D>::fill(Particles<D>& P, double t) {
  const std::size_t n0 = P.size();
  std::vector<std::size_t> zone_idx(P.size(), zones_.size());
  std::vector<ZoneValues> v;
  std::vector<double> z_s;
  for (std::size_t k = 0; k < zones_.size(); ++k) {
    v.push_back(values_[k].at(t));
    z_s.push_back(zones_[k].is_inlet() ? prm_.swl + v.back().eta : prm_.swl);
  }
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (is_buffer(P.kind[i])) zone_idx[i] = zone_of(P, i);
  }
  cells_.build(P.pos);
  std::vector<OpenBoundaryCounts> counts(zones_.size());
  refill_zones(P, cells_, zone_idx, z_s, 0.0, counts);
  cells_.build(P.pos);
  ExtrapolationCounts ex;
  set_values(P, cells_, zone_idx, v, z_s, ex);
  return P.size() - n0;
}

template <int D>
void OpenBoundaries<D>::convert(Particles<D>& P, const std::vector<ZoneValues>& v,
                                std::vector<std::uint8_t>& drop, std::vector<std::size_t>& zone_idx,
                                std::vector<Replacement>& replacements, OpenBoundaryStep& out) const {
  const std::size_t nz = zones_.size();
  for (std::size_t i = 0; i < drop.size(); ++i) {
    const ParticleKind kind = P.kind[i];
    if (kind == ParticleKind::fluid) {
      for (std::size_t k = 0; k < nz; ++k) {
        const BufferZone<D>& z = zones_[k];
        if (z.on_fluid_side(P.pos[i])) continue;
        // Where the zone flows into the fluid, a fluid particle converts only deeper than
        // reentry_depth: one that falls back a little is pushed out again (see the header).
        const bool inflowing = -z.outward() * v[k].u.at(P.pos[i][D - 1]) > 0.0;
        if (inflowing && !(z.depth(P.pos[i]) > prm_.reentry_depth_dp * prm_.dp)) break;
        if (z.inside(P.pos[i])) {
          P.kind[i] = z.kind();
          zone_idx[i] = k;
          ++out.zone[k].outflow;
          out.zone[k].outflow_kg += P.mass[i];
        } else {
          drop[i] = 1;
          ++out.zone[k].lost;
          out.zone[k].lost_kg += P.mass[i];
        }
        break;
      }
    } else if (is_buffer(kind)) {
      const std::size_t k = zone_of(P, i);
      assert(k < nz);
      const BufferZone<D>& z = zones_[k];
      if (z.on_fluid_side(P.pos[i])) {
        P.kind[i] = ParticleKind::fluid;
        ++out.zone[k].inflow;
        out.zone[k].inflow_kg += P.mass[i];
        replacements.push_back({z.replacement(P.pos[i]), k});
      } else if (z.beyond_outer_end(P.pos[i])) {
        drop[i] = 1;
        ++out.zone[k].removed;
        out.zone[k].removed_kg += P.mass[i];
      } else {
        zone_idx[i] = k;
      }
    }
  }
}

template <int D>
bool OpenBoundaries<D>::compact(Particles<D>& P, const std::vector<std::uint8_t>& drop,
                                std::vector<std::size_t>& zone_idx) {
  if (std::find(drop.begin(), drop.end(), 1) == drop.end()) return false;
  P.for_each_field([&drop](auto& field) {
    std::size_t w = 0;
    for (std::size_t r = 0; r < field.size(); ++r) {
      if (!drop[r]) field[w++] = field[r];
    }
    field.resize(w);
  });
  std::size_t w = 0;
  for (std::size_t r = 0; r < drop.size(); ++r) {
    if (!drop[r]) zone_idx[w++] = zone_idx[r];
  }
  zone_idx.resize(w);
  return true;
}

template <int D>
void OpenBoundaries<D>::add_replacements(Particles<D>& P,
                                         const std::vector<Replacement>& replacements,
                                         std::vector<std::size_t>& zone_idx,
                                         OpenBoundaryStep& out) const {
  const std::size_t n_listed = P.size();
  const double m = prm_.mass();
  for (const Replacement& r : replacements) {
    if (!(r.x[D - 1] < out.z_surface[r.zone])) continue;
    // A replacement goes where a particle already is when the flow has reversed within the zone
    // (the zone's particles came back one zone width): creating it anyway stacks buffer
    // particles and feeds the fluid more mass than leaves it (docs/decisions.md). An occupied
    // site, as for the refill, gets none.
    if (occupied(P, cells_, n_listed, r.x)) {
      ++out.zone[r.zone].skipped;
      continue;
    }
    P.add(r.x, Vec<D>::Zero(), prm_.eos.rho0, m, zones_[r.zone].kind());
    zone_idx.push_back(r.zone);
    ++out.zone[r.zone].created;
    out.zone[r.zone].created_kg += m;
  }
}

template <int D>
OpenBoundaryStep OpenBoundaries<D>::apply(Particles<D>& P, double t) {
  const std::size_t nz = zones_.size();
  OpenBoundaryStep out;
  out.zone.assign(nz, OpenBoundaryCounts{});
  std::vector<ZoneValues> v;
  for (std::size_t k = 0; k < nz; ++k) v.push_back(values_[k].at(t));

  // 1. Conversion.
  const std::size_t n = P.size();
  std::vector<std::uint8_t> drop(n, 0);
  std::vector<std::size_t> zone_idx(n, nz);
  std::vector<Replacement> replacements;
  convert(P, v, drop, zone_idx, replacements, out);

  // 2. Zone surfaces (outlets from the fluid as it is after the conversion).
  out.z_surface.resize(nz);
  for (std::size_t k = 0; k < nz; ++k) {
    bool fallback = false;
    out.z_surface[k] = zone_surface(P, k, t, fallback);
    if (fallback) ++out.extrapolation.surface_fallback;
  }

  // 3. Buffer particles above their zone's surface.
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = zone_idx[i];
    if (k >= nz || drop[i] || !(P.pos[i][D - 1] > out.z_surface[k])) continue;
    drop[i] = 1;
    zone_idx[i] = nz;
    ++out.zone[k].removed;
    out.zone[k].removed_kg += P.mass[i];
  }

  // 4. Compaction, then the replacements below the surface. One cell list on the compacted
  // particles serves the replacements, the refill (both check their own new particles by hand)
  // and the values (the ghost nodes read fluid only).
  const bool any_dropped = compact(P, drop, zone_idx);
  cells_.build(P.pos);
  add_replacements(P, replacements, zone_idx, out);

  // 5. Refill; 6. values.
  if (prm_.refill) refill_zones(P, cells_, zone_idx, out.z_surface, prm_.refill_margin_dp, out.zone);
  set_values(P, cells_, zone_idx, v, out.z_surface, out.extrapolation);

  for (std::size_t k = 0; k < nz; ++k) {
    out.counts.add(out.zone[k]);
    zone_totals_[k].add(out.zone[k]);
  }
  out.layout_changed = any_dropped || P.size() != n;
  totals_.add(out.counts);
  extrapolation_totals_.add(out.extrapolation);
  return out;
}

template <int D>
std::vector<double> OpenBoundaries<D>::gauge_positions(double offset) const {
  std::vector<double> x;
  for (const auto& z : zones_) x.push_back(z.x_into_fluid(offset));
  return x;
}

template <int D>
std::vector<double> measure_eta(const Particles<D>& P, const std::vector<double>& x,
                                const OpenBoundaryParams<D>& params, double z_low,
                                double z_high) {
  std::vector<double> eta;
  for (double xi : x) {
    Vec<D> at = Vec<D>::Zero();
    at[0] = xi;
    eta.push_back(surface_elevation<D>(P, at, z_low, z_high, params.h, params.dp,
                                       params.mass()) +
                  params.surface_fit_dp * params.dp - params.swl);
  }
  return eta;
}

template struct OpenBoundaryParams<2>;
template class OpenBoundaries<2>;
template std::vector<double> measure_eta<2>(const Particles<2>&, const std::vector<double>&,
                                            const OpenBoundaryParams<2>&, double, double);

}  // namespace wavebroker::sph
