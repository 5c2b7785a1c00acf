#pragma once
// Where a regular-wave theory holds: breaking limits that refuse a wave, and advice when a
// cheaper or a better theory fits (logged by the broker, returned in the welcome's source).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace wavebroker {
class JsonFields;
}

namespace wavebroker::waves {

/// Highest steady wave H_max [m] for wavelength L [m] in depth d [m]: Fenton (1990) eq. 32,
///   H_max/d = (0.141063 L' + 0.0095721 L'^2 + 0.0077829 L'^3)
///           / (1 + 0.078834 L' + 0.0317567 L'^2 + 0.0093407 L'^3),   L' = L/d.
double highest_wave(double wavelength, double depth);

/// Refuses (f.fail on key "H") a wave beyond breaking: H/d > 0.78, H/L > 0.142 tanh(kd)
/// (Miche), or H > H_max (Fenton 1990).
void refuse_breaking(const JsonFields& f, double H, double wavelength, double depth);

/// Advice for a source description: for a replay whose record had missing cells, repeated times
/// or gaps, that (with the counts and first places); with "kind", "H", "wavelength", "depth":
///  - airy or Stokes with Ursell number H L^2 / d^3 > 26 (the usual Stokes/cnoidal boundary);
///  - airy with H/H_max > 0.1, stokes2/3 with H/H_max > 0.4, stokes5 with H/H_max > 0.8:
///    nonlinearity beyond what the theory carries well; a better theory is named.
/// Thresholds are this project's choices (docs/wave_sources.md), not published limits.
std::vector<std::string> validity_warnings(const nlohmann::json& description);

}  // namespace wavebroker::waves
