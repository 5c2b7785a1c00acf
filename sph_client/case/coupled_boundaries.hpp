#pragma once
// The coupled part of a case run: the SPH domain's inlet and outlet buffer zones (sph/
// open_boundary.hpp) fed by the broker over the coupling protocol (coupling_client.hpp), the
// per-step exchange of the paper's section 4.3:
//
//   connect:   hello (scene: depth, dp, dt_c, inlet/outlet levels, gauges WG_in, WG_out, ...)
//              -> welcome: boundary values at t_start
//   advance, one coupling step t -> t + dt_c:
//     eta_WG = measure_eta(P, gauge_x)                 the SPH surface at every gauge, at t
//     eta_SPH = measure_eta(P, two_way_x)              two-way only: the surface along the
//                                                      domain (outside the mask), at t
//     reply  = step(eta_WG, eta_SPH)                   u_in(z), eta_in, u_out(z) at t + dt_c,
//                                                      corrected by the broker (eqs. 15, 16)
//     zones' values: linear in time from t to t + dt_c (ZoneValuesSource::set_levels)
//     SPH sub-steps until t + dt_c, the last one cut to end there (Solver::step(dt_limit)),
//     each followed by the zones' conversions (apply)
//   bye at the end.
//
// Coordinates. The case has the bed at z_bed and the still-water level at z_bed + depth; the
// protocol measures z up from the still-water level (PROTOCOL.md 5.1.1) and x along the flume
// in the case's own x, so the broker evaluates its source at the case's inlet and outlet x.

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "protocol/messages.hpp"
#include "client/coupling_client.hpp"
#include "sph_client/case/table_output.hpp"
#include "sph_client/sph/gauges.hpp"
#include "sph_client/sph/open_boundary.hpp"
#include "sph_client/sph/solver.hpp"

namespace wavebroker::sph {

/// "coupling.two_way": where the client samples eta_SPH for the broker's FNPF model.
struct TwoWayCase {
  double spacing = 0.0;  ///< [m] between samples; 0: 4 dp
  double x_begin = 0.0, x_end = 0.0;  ///< [m] the sampled stretch (default: WG_in to WG_out)
  protocol::TwoWaySettings settings;  ///< relaxation width, mask (not sampled)
};

struct CouplingSpec {
  bool enabled = false;
  double depth = 0.0;          ///< still-water depth d [m]
  double z_bed = 0.0;          ///< bed level in case coordinates [m]
  double inlet_x = 0.0;        ///< inlet threshold x [m] (buffer at smaller x)
  double outlet_x = 0.0;       ///< outlet threshold x [m] (buffer at larger x)
  int layers = 8;              ///< n_l buffer layers per zone (paper: 8)
  double gauge_offset = 0.0;  ///< WG_in / WG_out distance from the thresholds [m]
  double dt = 0.0;             ///< coupling step dt_c [s]
  std::vector<double> gauges_x;  ///< more gauges sent to the broker (checked there too) [m]
  nlohmann::json source;       ///< wave-source spec; null: the broker's default
  bool absorption = true;      ///< active absorption by the broker (eqs. 15-16)
  std::optional<TwoWayCase> two_way;  ///< absent: one-way coupling
  client::ClientOptions client;  ///< broker address (set from the command line)
};

class CoupledBoundaries {
 public:
  /// Adds the buffer particles of both zones to P (before the Solver is built). The domain box
  /// and the physics come from the solver configuration.
  CoupledBoundaries(const CouplingSpec& spec, const SolverConfig<2>& solver, double dp,
                    Particles<2>& P);

  /// Hello/welcome; throws client::CouplingError.
  void connect(const std::string& case_name);

  /// One coupling step (see the header); returns the SPH steps taken. Returns early, between
  /// two sub-steps, once *stop is set (a signal): the caller then ends the run.
  std::size_t advance(Solver<2>& solver, const std::atomic<bool>* stop = nullptr);

  void bye(const std::string& reason);

  /// gauges.csv columns this adds: t_wg (the SPH time the last request's gauges were measured
  /// at), then eta_<gauge> and target_<gauge> for WG_in, WG_out and the extra gauges G1, G2, ...
  /// (the measured value sent with the last request, and the source's own eta then).
  std::vector<Column> columns() const;
  std::vector<double> values() const;

  const OpenBoundaries<2>& zones() const { return ob_; }
  double coupling_time() const;          ///< time of the next request [s]
  std::uint64_t session_id() const { return session_; }
  std::uint64_t absorbed_steps() const { return absorbed_; }

 private:
  ZoneValues inlet_values(const protocol::BoundaryValues& v) const;
  /// Once per balance period (the source's T or Tp, else 1 s): a log line with the fluid count,
  /// mass and volume against the start and the zones' flows since the last line; a warning when
  /// fluid was lost (a particle that skipped a zone) or left the domain box.
  void report_balance(const Solver<2>& solver);
  ZoneValues outlet_values(const protocol::BoundaryValues& v) const;

  CouplingSpec spec_;
  OpenBoundaryParams<2> params_;
  OpenBoundaries<2> ob_;
  protocol::Scene scene_;
  std::unique_ptr<client::CouplingClient> client_;
  protocol::BoundaryValues last_;        // values at the current coupling time
  std::vector<double> eta_sent_, target_;  // last request's gauges and their targets
  std::vector<double> eta_two_way_;        // last request's eta_SPH at scene_.two_way_x
  double t_sent_ = kNaN;                   // SPH time they were measured at [s]
  std::uint64_t session_ = 0, absorbed_ = 0;
  std::vector<std::string> names_;
  struct Balance {
    double every = 1.0, next = 0.0;  // [s]
    bool started = false;
    std::size_t fluid0 = 0, excluded = 0;
    double mass0 = 0.0;
    OpenBoundaryCounts totals;         // all zones' totals at the last line
    OpenBoundaryCounts inlet, outlet;  // each zone's totals at the last line
  } balance_;
};

}  // namespace wavebroker::sph
