#pragma once
// The stand-alone SPH case file (JSON): everything `sph_client --case FILE.json --out DIR` needs.
// Every key is checked at start-up; a mistake names its key path ("case.physics.c0: expected a
// positive number"), unknown keys are refused (a misspelt option must not be silently ignored).
// The keys, their units and defaults are in docs/case_files.md; an example is
// examples/dambreak_2d/case.json.
//
// Only 2-D cases so far ("dimension": 2); 3-D case files are refused with a clear error.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sph_client/case/case_physics.hpp"
#include "sph_client/case/coupled_boundaries.hpp"
#include "sph_client/case/floating_bodies.hpp"
#include "sph_client/case/geometry.hpp"
#include "sph_client/sph/solver.hpp"

namespace wavebroker::sph {

struct GaugeSpec {
  enum class Kind { elevation, pressure, velocity, front };
  Kind kind = Kind::pressure;
  std::string name;                 ///< column name(s) in gauges.csv
  Vec<2> at = Vec<2>::Zero();       ///< pressure, velocity: the point; elevation: x of the line [m]
  double z_max = std::numeric_limits<double>::infinity();  ///< front: only fluid below [m]
};

struct OutputSpec {
  double vtk_every = 0.0;          ///< simulated seconds between VTK snapshots, 0 = none
  double gauges_every = 0.0;       ///< between gauges.csv rows, 0 = every step
  double diagnostics_every = 0.0;  ///< between diagnostics.csv rows, 0 = every step
  double progress_every = 2.0;     ///< wall-clock seconds between progress lines, 0 = none
};

struct CaseSpec {
  std::string name;
  std::string preset;              ///< the physics preset (case_physics.hpp)
  GeometrySpec2 geometry;
  SolverConfig<2> solver;
  double t_end = 0.0;              ///< [s]
  std::vector<GaugeSpec> gauges;
  OutputSpec output;
  bool domain_given = false;       ///< false: the domain box is derived from the particles
  double h_over_dp = 0.0;          ///< the resulting h/dp, for the log
  double h_swl = 0.0;              ///< depth behind c0 = coefsound sqrt(g h_swl) [m]
  double expected_velocity = 0.0;  ///< largest expected |v| [m/s] (given, or sqrt(2 g h_swl))
  std::vector<std::string> warnings;  ///< worth logging (c0 under 10 |v| expected, ...)
  bool stop_on_lost = false;       ///< stop the run when a particle leaves or goes bad
  CouplingSpec coupling;           ///< "coupling": open boundaries fed by the broker
  std::vector<BodyCase> bodies;    ///< "bodies": rigid bodies (their shapes: geometry.bodies)
};

/// Reads and checks a case; `where` prefixes error paths (e.g. "case"); relative data files (a
/// paddle signal) are looked for under `base_dir` (the case file's folder; "" = the working
/// directory). Throws InputError.
CaseSpec read_case(const nlohmann::json& j, const std::string& where = "case",
                   const std::string& base_dir = "");

/// Parses the file (JSON syntax errors give the position); read_case reads the result. Command-
/// line overrides (sph_client --case-dp, --t-end) are applied to this JSON, so they are checked alike.
nlohmann::json load_case_json(const std::string& path);

/// load_case_json then read_case.
CaseSpec load_case(const std::string& path);

/// Completes the part that depends on the particles: the domain box, unless given (the
/// particles' box widened by 2h sideways and below, and by the fluid's height above, for
/// splashes). Checks the given box holds every particle.
void finish_case(CaseSpec& spec, const Geometry2& geometry);

}  // namespace wavebroker::sph
