#pragma once
// When the source's wave has reached each gauge of a session, so that the live accuracy checks
// (accuracy_monitor.hpp) judge the SPH domain only once there is a wave to judge: before that a
// gauge sees still water against a target that is already moving (the source is defined
// everywhere at once, the SPH domain is filled from its inlet), and the checks would warn about
// an error that is only the wave's travel time.
//
//   t_start,i = t_ramp + |x_i - x_inlet| / c_g + one window
//
//   t_ramp   end of the source's start-up ramp (WaveSource::ramping, found by bisection to 1 ms)
//   c_g      linear group velocity of the source's period (WaveSource::period) in the scene's depth:
//            c_g = c/2 (1 + 2kd / sinh 2kd) (Dean & Dalrymple 1991, eq. 4.71); without a period
//            (replayed records) sqrt(g d), the fastest a wave travels, so checks start early
//   window   the first wave to arrive is itself still ramped; one more window lets it pass
#include <optional>
#include <vector>

#include "protocol/messages.hpp"
#include "wave_sources/wave_source.hpp"

namespace wavebroker::server {

/// End of the source's ramp [s]: 0 when it does not ramp at t = 0; at most 1e4 s.
double ramp_end(const waves::WaveSource& source);

/// Linear group velocity [m/s] of a wave of `period` [s] in depth d [m]; sqrt(g d) without one.
double group_velocity(std::optional<double> period, double depth, double g);

/// t_start for every gauge of the scene [s] (formula above); window [s] > 0.
std::vector<double> check_start_times(const waves::WaveSource& source,
                                      const protocol::Scene& scene, double window);

}  // namespace wavebroker::server
