#include "sph_client/case/coupled_boundaries.hpp"

#include <algorithm>
#include <cmath>

#include "common/input_error.hpp"
#include "common/log.hpp"

namespace wavebroker::sph {

namespace {

BufferZoneSpec zone_spec(const CouplingSpec& c, double dp, double z_top, bool inlet) {
  BufferZoneSpec z;
  z.kind = inlet ? ParticleKind::inlet : ParticleKind::outlet;
  z.side = inlet ? BufferZoneSpec::Side::left : BufferZoneSpec::Side::right;
  z.x_threshold = inlet ? c.inlet_x : c.outlet_x;
  z.layers = c.layers;
  z.dp = dp;
  z.z_bed = c.z_bed;
  z.z_top = z_top;
  return z;
}

ZoneValues still() {
  ZoneValues v;
  v.u = VelocityProfile::uniform(0.0);
  return v;
}

}  // namespace

CoupledBoundaries::CoupledBoundaries(const CouplingSpec& spec, const SolverConfig<2>& solver,
                                     double dp, Particles<2>& P)
    : spec_(spec),
      params_([&] {
        OpenBoundaryParams<2> p;
        p.eos = solver.interaction.eos;
        p.g = -solver.interaction.gravity[1];
        p.h = solver.interaction.h;
        p.dp = dp;
        p.swl = spec.z_bed + spec.depth;
        p.domain_lower = solver.domain_lower;
        p.domain_upper = solver.domain_upper;
        return p;
      }()),
      ob_(params_) {
  const double z_top = solver.domain_upper[1];
  ob_.add_zone(zone_spec(spec, dp, z_top, true), ZoneValuesSource(still()));
  ob_.add_zone(zone_spec(spec, dp, z_top, false), ZoneValuesSource(still()));
  ob_.fill(P, 0.0);

  scene_.g = params_.g;
  scene_.depth = spec.depth;
  scene_.dp = dp;
  scene_.dt_coupling = spec.dt;
  std::vector<double> levels;  // buffer rows from the bed up to 1.5 d, relative to the SWL
  for (double z = spec.z_bed + 0.5 * dp; z <= spec.z_bed + 1.5 * spec.depth + 1e-12; z += dp) {
    levels.push_back(z - params_.swl);
  }
  scene_.inlet = {spec.inlet_x, levels};
  scene_.outlet = {spec.outlet_x, levels};
  scene_.gauge_x = ob_.gauge_positions(spec.gauge_offset);
  for (double x : spec.gauges_x) scene_.gauge_x.push_back(x);
  scene_.absorption = spec.absorption;
  if (spec.two_way) {
    const TwoWayCase& w = *spec.two_way;
    const double step = w.spacing > 0.0 ? w.spacing : 4.0 * dp;
    const auto n = static_cast<long>(std::floor((w.x_end - w.x_begin) / step + 1e-9));
    for (long i = 0; i <= n; ++i) {
      const double x = w.x_begin + static_cast<double>(i) * step;
      const bool masked = w.settings.mask_end > w.settings.mask_begin && x >= w.settings.mask_begin &&
                          x <= w.settings.mask_end;
      if (!masked) scene_.two_way_x.push_back(x);
    }
    scene_.two_way = w.settings;
  }
  names_ = {"WG_in", "WG_out"};
  for (std::size_t k = 0; k < spec.gauges_x.size(); ++k) names_.push_back(std::string("G").append(std::to_string(k + 1)));
}

void CoupledBoundaries::connect(const std::string& case_name) {
  // (appends, not operator+ on a literal: GCC 12 warns falsely about that, -Wrestrict)
  spec_.client.client_name = "sph_client (";
  spec_.client.client_name.append(case_name).append(")");
  client_ = std::make_unique<client::CouplingClient>(spec_.client);
  const protocol::Welcome& w = client_->connect(scene_, spec_.source);
  session_ = w.session_id;
  last_ = w.initial;
  target_ = w.initial.eta_target;
  eta_sent_.assign(scene_.gauge_x.size(), kNaN);
  logger("client")->info("coupled: session {} with {}, source {}; inlet x = {}, outlet x = {}, "
                         "{} levels, gauges at {}, dt_c = {} s, absorption {}, two-way {}",
                         w.session_id, w.broker, w.source.dump(), spec_.inlet_x, spec_.outlet_x,
                         scene_.inlet.z.size(), nlohmann::json(scene_.gauge_x).dump(), spec_.dt,
                         spec_.absorption ? "on" : "off",
                         scene_.two_way ? std::to_string(scene_.two_way_x.size()) + " samples"
                                        : std::string("off"));
  if (w.period && *w.period > 0.0) balance_.every = *w.period;
  ob_.values(0) = ZoneValuesSource(inlet_values(last_));
  ob_.values(1) = ZoneValuesSource(outlet_values(last_));
}

ZoneValues CoupledBoundaries::inlet_values(const protocol::BoundaryValues& v) const {
  ZoneValues z;
  for (std::size_t k = 0; k < scene_.inlet.z.size(); ++k) z.u.z.push_back(scene_.inlet.z[k] + params_.swl);
  z.u.u = v.u_in;
  z.eta = v.eta_in;
  return z;
}

ZoneValues CoupledBoundaries::outlet_values(const protocol::BoundaryValues& v) const {
  ZoneValues z;
  for (std::size_t k = 0; k < scene_.outlet.z.size(); ++k) z.u.z.push_back(scene_.outlet.z[k] + params_.swl);
  z.u.u = v.u_out;
  z.eta = 0.0;  // extrapolated from the fluid, not imposed (paper table 1)
  return z;
}

double CoupledBoundaries::coupling_time() const { return client_ ? client_->time() : 0.0; }

std::size_t CoupledBoundaries::advance(Solver<2>& solver, const std::atomic<bool>* stop) {
  const double t0 = client_->time();
  t_sent_ = solver.time();
  const double z_low = spec_.z_bed, z_high = params_.domain_upper[1];
  eta_sent_ = measure_eta<2>(solver.particles(), scene_.gauge_x, params_, z_low, z_high);
  if (!scene_.two_way_x.empty()) {
    eta_two_way_ = measure_eta<2>(solver.particles(), scene_.two_way_x, params_, z_low, z_high);
  }
  target_ = last_.eta_target;  // the source's eta at t0, what eta_sent_ is compared with
  const protocol::StepReply& r = client_->step(eta_sent_, eta_two_way_);
  if (r.flags & protocol::step_flag_absorption) ++absorbed_;
  const double t1 = r.values.t;
  ob_.values(0).set_levels(t0, inlet_values(last_), t1, inlet_values(r.values));
  ob_.values(1).set_levels(t0, outlet_values(last_), t1, outlet_values(r.values));
  last_ = r.values;
  // Sub-steps end exactly at t1: the last one is cut to what is left, so the gauges measured at
  // the start of the next call are at the coupling time the broker takes them for.
  std::size_t steps = 0;
  const double tol = 1e-12 * std::max(1.0, std::abs(t1));
  while (solver.time() < t1 - tol) {
    if (stop && stop->load()) break;
    solver.step(t1 - solver.time());
    solver.edit_particles([&](Particles<2>& P, double t) { return ob_.apply(P, t).layout_changed; });
    ++steps;
  }
  report_balance(solver);
  return steps;
}

void CoupledBoundaries::report_balance(const Solver<2>& solver) {
  const Particles<2>& P = solver.particles();
  const auto fluid = [&](std::size_t& n, double& mass, double& volume) {
    n = 0;
    mass = volume = 0.0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.kind[i] != ParticleKind::fluid) continue;
      ++n;
      mass += P.mass[i];
      volume += P.mass[i] / P.rho[i];
    }
  };
  std::size_t n = 0;
  double mass = 0.0, volume = 0.0;
  if (!balance_.started) {
    fluid(balance_.fluid0, balance_.mass0, volume);
    balance_.started = true;
    balance_.next = solver.time() + balance_.every;
    return;
  }
  if (solver.time() < balance_.next - 1e-9) return;
  balance_.next += balance_.every;
  fluid(n, mass, volume);
  const OpenBoundaryCounts& now = ob_.totals();
  const OpenBoundaryCounts& was = balance_.totals;
  const OpenBoundaryCounts& in_now = ob_.zone_totals(0);  // zones added in this order above
  const OpenBoundaryCounts& out_now = ob_.zone_totals(1);
  const std::size_t excluded = solver.health().excluded;
  const auto pct = [](double a, double b) { return b > 0.0 ? 100.0 * (a / b - 1.0) : 0.0; };
  const bool trouble = now.lost > was.lost || excluded > balance_.excluded;
  auto* log = logger("client").get();
  log->log(trouble ? spdlog::level::warn : spdlog::level::info,
           "balance at t = {:.3f} s: {} fluid particles ({:+.2f} % of the start), mass {:.5g} kg/m "
           "({:+.2f} %), volume {:.5g} m^2; over the last {:.4g} s: inflow {}, outflow {} "
           "(inlet {} in / {} out, outlet {} in / {} out), created {}, skipped {}, removed {}, "
           "lost {}, left the domain {}",
           solver.time(), n, pct(static_cast<double>(n), static_cast<double>(balance_.fluid0)),
           mass, pct(mass, balance_.mass0), volume, balance_.every, now.inflow - was.inflow,
           now.outflow - was.outflow, in_now.inflow - balance_.inlet.inflow,
           in_now.outflow - balance_.inlet.outflow, out_now.inflow - balance_.outlet.inflow,
           out_now.outflow - balance_.outlet.outflow, now.created - was.created,
           now.skipped - was.skipped, now.removed - was.removed, now.lost - was.lost,
           excluded - balance_.excluded);
  balance_.totals = now;
  balance_.inlet = in_now;
  balance_.outlet = out_now;
  balance_.excluded = excluded;
}

void CoupledBoundaries::bye(const std::string& reason) {
  if (client_) client_->bye(reason);
}

std::vector<Column> CoupledBoundaries::columns() const {
  std::vector<Column> c{{"t_wg", "s"}};
  for (const auto& n : names_) {
    c.push_back({"eta_" + n, "m"});
    c.push_back({"target_" + n, "m"});
  }
  return c;
}

std::vector<double> CoupledBoundaries::values() const {
  std::vector<double> v{t_sent_};
  for (std::size_t k = 0; k < names_.size(); ++k) {
    v.push_back(k < eta_sent_.size() ? eta_sent_[k] : kNaN);
    v.push_back(k < target_.size() ? target_[k] : kNaN);
  }
  return v;
}

}  // namespace wavebroker::sph
