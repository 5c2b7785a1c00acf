#pragma once
// The messages of one coupling session, as typed values. Encoding is in codec.hpp; the
// byte-exact layout is in PROTOCOL.md. Units are SI; z is up from still water level, x along
// the flume.
//
// Call order of a session (client C, broker B):
//   C: hello           -> B: welcome        (or error, then close)
//   C: step_request k  -> B: step_reply k   (k = 0, 1, 2, ... with no gaps)
//   C: control         -> B: control_reply  (any time after welcome)
//   C: bye             -> B: bye, close     (B may also send bye on shutdown, or error)

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "protocol/protocol_error.hpp"

namespace wavebroker::protocol {

/// A vertical line of buffer particles: where the SPH solver wants velocities.
struct BoundaryLine {
  double x = 0.0;          ///< [m] position of the line along the flume
  std::vector<double> z;   ///< [m] buffer-particle levels, up from still water level
};

/// hello.scene.two_way: two-way coupling (paper eqs. 17, 18): the broker blends the client's
/// eta_SPH at two_way_x into its FNPF model's free surface over [two_way_x.front(), .back()].
struct TwoWaySettings {
  double relax_width = 0.0;  ///< [m] B of eq. (18) at each end of the blended stretch
  double mask_begin = 0.0;   ///< [m] a stretch around the structure left out (none when equal)
  double mask_end = 0.0;
};

/// What the SPH client tells the broker about its domain in the hello.
struct Scene {
  double g = 9.81;              ///< [m/s^2] gravity
  double depth = 0.0;           ///< [m] still water depth d at the SPH domain
  double dp = 0.0;              ///< [m] SPH particle spacing
  double dt_coupling = 0.0;     ///< [s] coupling step Δt_c
  double t_start = 0.0;         ///< [s] simulated time of step 0
  BoundaryLine inlet;           ///< inlet buffer levels (u imposed, η imposed)
  BoundaryLine outlet;          ///< outlet buffer levels (u imposed)
  std::vector<double> gauge_x;  ///< [m] wave gauges; [0] = WG_in, [1] = WG_out by convention
  std::vector<double> two_way_x;  ///< [m] positions where the client sends η_SPH (two-way)
  /// Active absorption (eqs. 15-16, G = sqrt(g/d)) from WG_in = gauge_x[0], WG_out = gauge_x[1];
  /// false: u as the source gives it.
  bool absorption = true;
  std::optional<TwoWaySettings> two_way;  ///< absent: one-way (two_way_x, if any, only recorded)
};

/// A hello that takes up a session a broker restarted with --resume still knows (PROTOCOL.md §8,
/// "Resuming").
struct Resume {
  std::uint64_t session_id = 0;
  std::string token;           ///< welcome.resume_token of the session's first welcome
  std::uint64_t next_step = 0;  ///< the step the client sends next
};

struct Hello {
  std::uint16_t protocol_version = 0;
  std::string client_name;
  Scene scene;
  nlohmann::json source;  ///< wave-source spec; null means "the broker's default"
  std::optional<Resume> resume = {};
};

/// Boundary values at one instant: what the SPH solver imposes at its buffers.
struct BoundaryValues {
  double t = 0.0;                  ///< [s] time the values hold for
  double eta_in = 0.0;             ///< [m] surface elevation at the inlet
  std::vector<double> u_in;        ///< [m/s] horizontal velocity at each inlet level
  std::vector<double> u_out;       ///< [m/s] horizontal velocity at each outlet level
  std::vector<double> eta_target;  ///< [m] the source's own η at each gauge (η_AWAS)
};

struct Welcome {
  std::uint64_t session_id = 0;
  std::uint16_t protocol_version = 0;
  std::string broker;       ///< broker name and version
  nlohmann::json source;    ///< description of the source serving this session
  BoundaryValues initial;   ///< values at scene.t_start, to start the time interpolation
  std::optional<double> period;  ///< [s] the source's wave period; absent for sources without one
  std::string resume_token = {};  ///< what a hello's resume names to take the session up again
  std::optional<std::uint64_t> resume_from = {};  ///< answering a resume: the step the broker expects
                                             ///< next (`initial` then holds for that step's t)
};

/// Step k: the client is at time t (= t_start + k·dt) and asks for the values at t + dt.
struct StepRequest {
  std::uint64_t step = 0;
  double t = 0.0;                   ///< [s] start of the coupling step
  double dt = 0.0;                  ///< [s] length of the coupling step
  std::vector<double> eta_gauge;    ///< [m] η measured at each scene.gauge_x at time t
  std::vector<double> eta_two_way;  ///< [m] η_SPH at each scene.two_way_x at time t
};

/// Flags of a step reply (bit set).
enum StepFlags : std::uint32_t {
  step_flag_ramp = 1u << 0,        ///< the source's ramp-up is still active
  step_flag_crossfade = 1u << 1,   ///< a source swap is being cross-faded
  step_flag_absorption = 1u << 2,  ///< active absorption corrected u_in/u_out
  step_flag_clamped = 1u << 3,     ///< some levels were above the surface (given surface values)
};

struct StepReply {
  std::uint64_t step = 0;
  std::uint32_t flags = 0;
  BoundaryValues values;  ///< values at t + dt of the request
};

/// control: {"command": "swap_source" | "status" | "shutdown", ...}; see PROTOCOL.md §5.3. The
/// decoder checks the keys and their types; the body is kept as JSON for the session to act on.
struct Control {
  nlohmann::json body;
};

struct ControlReply {
  nlohmann::json body;
};

struct ErrorMessage {
  ErrorCode code = ErrorCode::internal;
  std::string message;
};

struct Bye {
  std::string reason;
};

}  // namespace wavebroker::protocol
