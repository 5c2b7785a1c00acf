#pragma once
// The interface every wave source implements: free-surface elevation and orbital velocities of a
// long-crested wave field, queried at any (x, z, t).
//
// Conventions: SI units; x [m] along the flume; z [m] up from still water level (bed at z = -d);
// t [s] simulated time. Queries with z above the local surface eta(x, t) or below the bed are a
// caller's mistake and throw std::domain_error: a source never extrapolates silently.
//
// Call order: construct (from a spec, see make_source), then for each time level
// advance_to(t) once, then any number of eta/u/w queries at that t. Analytic sources ignore
// advance_to; time-stepping sources (FNPF, replay) use it.

#include <cstddef>
#include <memory>
#include <optional>
#include <span>

#include <nlohmann/json.hpp>

namespace wavebroker::waves {

class WaveSource {
 public:
  virtual ~WaveSource() = default;

  /// Surface elevation eta(x, t) [m].
  virtual double eta(double x, double t) const = 0;
  /// Horizontal orbital velocity u(x, z, t) [m/s]; requires -d <= z <= eta(x, t).
  virtual double u(double x, double z, double t) const = 0;
  /// Vertical orbital velocity w(x, z, t) [m/s]; requires -d <= z <= eta(x, t).
  virtual double w(double x, double z, double t) const = 0;

  /// u at every level z[i] of the vertical line at x, written to out[i] (same size as z).
  /// Levels above the instantaneous surface get the velocity at the surface (what a client's
  /// inactive buffer particles up there are given); returns how many levels that was. Levels
  /// below the bed throw. The default loops over u(); sources override it to share the work
  /// that does not depend on z.
  virtual std::size_t u_profile(double x, std::span<const double> z, double t,
                                std::span<double> out) const;

  /// Steps the source's state to time t (no-op for analytic sources).
  virtual void advance_to(double t) { (void)t; }

  /// Whether the start-up ramp still scales the wave at time t.
  virtual bool ramping(double t) const { (void)t; return false; }

  /// The wave's period [s]: T of a regular wave, the peak period Tp of a spectrum; none for
  /// sources without one (a replayed record, still water).
  virtual std::optional<double> period() const { return std::nullopt; }

  /// Kind, parameters and derived quantities (depth, period, wavelength, ...) as JSON.
  virtual nlohmann::json describe() const = 0;

  /// Still water depth d [m] the source was built for.
  virtual double depth() const = 0;
};

using WaveSourcePtr = std::unique_ptr<WaveSource>;

/// Throws std::domain_error unless -depth <= z <= eta (with a 1e-12 m allowance for round-off).
void require_in_water(double z, double eta, double depth, const char* what);

}  // namespace wavebroker::waves
