#include "wave_sources/source_factory.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/format.hpp"
#include "common/json_fields.hpp"
#include "wave_sources/fnpf/fnpf_spec.hpp"
#include "wave_sources/linear_wave.hpp"
#include "wave_sources/stokes_wave.hpp"
#include "wave_sources/irregular_wave.hpp"
#include "wave_sources/replay_wave.hpp"
#include "wave_sources/spec_keys.hpp"
#include "wave_sources/stream_function_wave.hpp"
#include "wave_sources/validity.hpp"

namespace wavebroker::waves {
namespace {

/// kd range where the solvers are tested and cosh(5 k (z + d)) stays far from overflow.
void check_kd(const JsonFields& f, double kd, double max_kd) {
  if (!(kd >= 1e-4 && kd <= max_kd)) {
    f.fail("T", "gives kd = " + number_text(kd) + " outside the supported range [1e-4, " +
                    number_text(max_kd) + "]");
  }
}

WaveSourcePtr make_airy(const JsonFields& f, double depth, double g) {
  f.only({"kind", "H", "T", "depth", "phase", "direction", "ramp_periods"});
  const RegularKeys r = read_regular(f, depth);
  auto wave = std::make_unique<LinearWave>(
      LinearWaveParams{r.H, r.T, depth, g, r.phase, r.direction, r.ramp_periods});
  check_kd(f, wave->wavenumber() * depth, 200.0);
  refuse_breaking(f, r.H, wave->wavelength(), depth);
  return wave;
}

WaveSourcePtr make_stokes(const JsonFields& f, int order, double depth, double g) {
  f.only({"kind", "H", "T", "depth", "phase", "direction", "ramp_periods", "current",
          "current_value"});
  const RegularKeys r = read_regular(f, depth);
  StokesParams p;
  p.order = order;
  p.H = r.H;
  p.T = r.T;
  p.depth = depth;
  p.g = g;
  p.phase = r.phase;
  p.direction = r.direction;
  p.ramp_periods = r.ramp_periods;
  p.current = current_key(f);
  p.current_value = f.number_or("current_value", 0.0);
  const double k_linear = LinearWave({r.H, r.T, depth, g, 0.0, 1, 0.0}).wavenumber();
  check_kd(f, k_linear * depth, 50.0);
  std::unique_ptr<StokesWave> wave;
  try {
    wave = std::make_unique<StokesWave>(p);
  } catch (const std::runtime_error& e) {
    f.fail("H", e.what());
  }
  refuse_breaking(f, r.H, wave->wavelength(), depth);
  // Fenton's own programs refuse Stokes theory for L/d > 10 (Fenton 1990); past it the series
  // gives crests below still water or troughs above it.
  if (wave->wavelength() / depth > 10.0) {
    f.fail("T", "gives L/d = " + number_text(wave->wavelength() / depth) +
                    " > 10, where Stokes theory fails (Fenton 1990); use \"streamfunction\"");
  }
  const nlohmann::json d = wave->describe();
  if (!(d["crest"].get<double>() > 0.0 && d["trough"].get<double>() < 0.0)) {
    f.fail("H", "stokes" + std::to_string(order) + " gives crest " + d["crest"].dump() +
                    " m and trough " + d["trough"].dump() +
                    " m about the mean level: outside the theory's range; use \"streamfunction\"");
  }
  return wave;
}

WaveSourcePtr make_kind(const nlohmann::json& spec, double depth, double g, const std::string& path,
                        const SourcePolicy& policy);

}  // namespace

WaveSourcePtr make_source(const nlohmann::json& spec, double depth, double g,
                          const std::string& path, const SourcePolicy& policy) {
  if (!(depth > 0.0) || !(g > 0.0)) {
    throw InputError(path + ": scene depth and g must be positive to build a wave source");
  }
  try {
    return make_kind(spec, depth, g, path, policy);
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw InputError(path + ": the source is too large to build");
  } catch (const std::exception& e) {  // numerics refusing odd input: still the user's spec
    throw InputError(path + ": " + e.what());
  }
}

namespace {

WaveSourcePtr make_kind(const nlohmann::json& spec, double depth, double g,
                        const std::string& path, const SourcePolicy& policy) {
  JsonFields f(spec, path);
  const std::string kind = f.string("kind");
  if (kind == "airy") return make_airy(f, depth, g);
  if (kind == "stokes2") return make_stokes(f, 2, depth, g);
  if (kind == "stokes3") return make_stokes(f, 3, depth, g);
  if (kind == "stokes5") return make_stokes(f, 5, depth, g);
  if (kind == "streamfunction") return make_streamfunction(f, depth, g);
  if (kind == "irregular") return make_irregular(f, depth, g);
  if (kind == "replay") return make_replay(f, depth, g, policy.files);
  if (kind == "fnpf") return fnpf::make_fnpf(f, depth, g, policy);
  constexpr const char* kAvailable =
      "available: airy, stokes2, stokes3, stokes5, streamfunction, irregular, replay, fnpf";
  f.fail("kind", "unknown wave-source kind " + excerpt(kind) + " (" + kAvailable + ")");
}

}  // namespace

}  // namespace wavebroker::waves
