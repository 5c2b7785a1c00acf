#pragma once
// The protocol's limits and the checks a broker makes on what a client sends, as pure functions
// (PROTOCOL.md §5.1.1 for the scene, §8 for the steps). Each check throws ProtocolError with the
// code the text gives and a message that names the key.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "protocol/messages.hpp"

namespace wavebroker::protocol {

/// A closed range [lo, hi] of a number on the wire.
struct Range {
  double lo, hi;
  bool holds(double v) const { return v >= lo && v <= hi; }  // false for NaN
};

// Ranges (PROTOCOL.md §5.1.1). Decision: wide enough for any laboratory or field scene, narrow
// enough that the arithmetic stays meaningful: with |t| <= kTimeLimit and dt >= kDt.lo, t + dt
// lies at least 8 000 ulps past t, and kTimeTolerance stays below a quarter of a step.
inline constexpr Range kGravity{0.1, 100.0};        ///< g [m/s^2]
inline constexpr Range kDepth{1e-3, 1e4};           ///< d [m]
inline constexpr double kMinDp = 1e-6;              ///< dp [m], at most the depth
inline constexpr Range kDt{1e-6, 10.0};             ///< dt_coupling and every step's dt [s]
inline constexpr double kTimeLimit = 1e6;           ///< |t_start|, |t|, |t + dt| [s]
inline constexpr double kPositionLimit = 1e6;       ///< |x| of lines, gauges, two-way, mask [m]
inline constexpr Range kFadeTime{0.0, 3600.0};      ///< swap_source fade_time [s]

// Sizes. With at most kMaxSceneValues values in n_in + n_out + n_gauge every frame the broker
// sends fits the 1 MiB payload limit: a JSON number takes at most 24 bytes, so the welcome stays
// under kLargestWelcome with a description of at most kMaxDescription bytes.
inline constexpr std::size_t kMaxSceneValues = 40000;    ///< n_in + n_out + n_gauge
inline constexpr std::size_t kMaxTwoWay = 65536;         ///< n_two_way
inline constexpr std::size_t kMaxClientName = 256;       ///< bytes of UTF-8
inline constexpr std::size_t kMaxByeReason = 256;        ///< bytes of UTF-8
inline constexpr std::size_t kMaxAuth = 256;             ///< bytes of a control's "auth" (the secret is 64)
inline constexpr std::size_t kMaxDescription = 32768;    ///< bytes of the source's description
inline constexpr std::size_t kMaxErrorMessage = 4096;    ///< bytes of an error frame's message
inline constexpr std::size_t kMaxSessionsListed = 256;   ///< entries of a broker-wide status
inline constexpr std::size_t kLargestWelcome = 1048576;  ///< bound on a welcome payload [bytes]

/// The broker's name of gauge i (PROTOCOL.md §5.1.1): "WG_in" (0), "WG_out" (1), "G1", "G2", ...
std::string gauge_name(std::size_t i);

/// |t - expected| <= min(1e-9 max(1, |expected|), dt / 4): relative round-off as clients
/// accumulate t, capped so that a time one step of dt off never passes.
bool same_time(double t, double expected, double dt);

/// The scene rules of PROTOCOL.md §5.1.1; throws ProtocolError(bad_scene) naming the key.
void validate_scene(const Scene& scene);

/// What the session expects of the next step request.
struct StepExpectation {
  std::uint64_t step = 0;
  double t = 0.0;             ///< [s] previous t + dt (t_start for step 0)
  double dt_previous = 0.0;   ///< [s] previous dt (dt_coupling for step 0), for same_time
  bool nan_two_way = false;   ///< NaN allowed in eta_two_way (two_way present); always in eta_gauge
};

/// The step rules of PROTOCOL.md §8, in the order the text gives; throws ProtocolError
/// (step_out_of_order, non_finite or wrong_length).
void check_step(const StepRequest& request, const StepExpectation& expected, const Scene& scene);

/// Throws ProtocolError(non_finite) naming `what[i]` if any value is NaN or infinite; with
/// `nan_allowed` only infinity is refused (NaN marks a missing reading).
void require_finite(std::span<const double> values, const char* what, bool nan_allowed = false);

}  // namespace wavebroker::protocol
