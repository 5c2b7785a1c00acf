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

#include <array>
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

/// The factor G [1/s] of eqs. 15-16 (u corrected by G times the elevation error).
enum class AbsorptionGain : std::uint8_t {
  shallow_water,  ///< G = sqrt(g/d), the paper's eqs. 15-16
  piston,         ///< G = omega (sinh 2kd + 2kd) / (4 sinh^2 kd) at the source's period
  given,          ///< G = AbsorptionSettings::gain_value
  linear,         ///< G(z) = omega cosh k(z + d) / sinh kd per level, at the source's period
};

/// hello.scene.absorption: active absorption at the open boundaries (paper eqs. 15-16), done by
/// the broker from the measured gauges WG_in = gauge_x[0] and WG_out = gauge_x[1].
struct AbsorptionSettings {
  bool inlet = true;                  ///< correct u_in (eq. 15); needs gauge_x[0]
  bool outlet = true;                 ///< correct u_out (eq. 16); needs gauge_x[1]
  double filter_time = 0.0;           ///< [s] first-order low-pass time constant; 0: no filter
  std::optional<double> start_time;   ///< [s] no correction before; absent: while the source ramps
  AbsorptionGain gain = AbsorptionGain::shallow_water;
  double gain_value = 0.0;            ///< [1/s] G for AbsorptionGain::given
  /// [s] per boundary ([0] inlet, [1] outlet): the error e = eta_WG - eta_AWAS is applied this
  /// much later (e(t - delay)); 0: the paper
  std::array<double, 2> delay{0.0, 0.0};
  /// per boundary: delay = the gauge's distance from its boundary over the source's linear phase
  /// speed, less one coupling step (the time an outgoing error wave takes from the gauge to the
  /// buffer zone); delay[k] is then unused
  std::array<bool, 2> delay_travel_time{false, false};
};

/// hello.scene.two_way: two-way coupling (paper eqs. 17, 18): the broker blends the client's
/// eta_SPH at two_way_x into its FNPF model's free surface over [two_way_x.front(), .back()].
struct TwoWaySettings {
  double relax_width = 0.0;  ///< [m] B of eq. (18) at each end of the blended stretch
  double mask_begin = 0.0;   ///< [m] a stretch around the structure left out (none when equal)
  double mask_end = 0.0;
  double filter_width = 0.0;  ///< [m] moving average of eta_SPH along x; 0: none
  /// [s] nudging time scale tau: each FNPF step of dt moves eta by (1 - exp(-dt / tau)) f_rel of
  /// its difference from eta_SPH; 0 overwrites (eq. 17 as the paper applies it). The default is
  /// why the heaving box with a damper runs (docs/validation/two_way_and_full_flume.md).
  double relax_time = 0.05;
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
  std::optional<AbsorptionSettings> absorption;  ///< absent: no absorption (u as the source gives it)
  std::optional<TwoWaySettings> two_way;  ///< absent: one-way (two_way_x, if any, only recorded)
};

struct Hello {
  std::uint16_t protocol_version = 0;
  std::string client_name;
  Scene scene;
  nlohmann::json source;  ///< wave-source spec; null means "the broker's default"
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

/// control: {"command": "swap_source" | "status" | "shutdown", ...}; see PROTOCOL.md.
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
