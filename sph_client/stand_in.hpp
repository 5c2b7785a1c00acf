#pragma once
// A scripted stand-in for the SPH solver: it exercises the coupling protocol with a realistic
// scene (levels, gauges, time stepping) but MEASURES NOTHING PHYSICAL. As its "measured" gauge
// elevations it sends back the broker's own target elevations of the previous step, so active
// absorption would see zero error. It is replaced by the real SPH loop once that lands.

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "protocol/messages.hpp"
#include "client/coupling_client.hpp"

namespace wavebroker::client {

/// A flume scene: inlet buffer at x = 0, outlet at x = length, levels every dp from the bed
/// (first at -d + dp/2) up to +d/2, gauges WG_in and WG_out 8 dp inside the buffers.
protocol::Scene flume_scene(double depth, double dp, double length, double dt_coupling);

struct StandInOptions {
  ClientOptions client;
  protocol::Scene scene;
  nlohmann::json source;          ///< null: the broker's default
  std::uint64_t steps = 500;
  std::uint64_t progress_every = 100;  ///< log a progress line every so many steps
};

struct StandInSummary {
  std::uint64_t session_id = 0;
  std::uint64_t steps = 0;
  double t_end = 0.0;          ///< [s] simulated time reached
  double wall_seconds = 0.0;
  double mean_rtt_us = 0.0;    ///< mean step round trip [µs]
  double max_abs_u_in = 0.0;   ///< [m/s] largest inlet velocity received
  double max_abs_eta_in = 0.0; ///< [m]
};

/// Runs hello, `steps` steps (a status control half-way) and bye; throws CouplingError.
StandInSummary run_stand_in(const StandInOptions& options);

}  // namespace wavebroker::client
