#pragma once
// Builds a wave source from its JSON spec, e.g. {"kind": "airy", "H": 0.1, "T": 1.2}.
// Unknown keys and impossible values throw InputError naming the key (path prefix "source").
// Keys of every kind are documented in docs/wave_sources.md.

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "common/file_access.hpp"
#include "wave_sources/wave_source.hpp"

namespace wavebroker::waves {

/// What a spec may make the process do besides computing: which files it may read and write,
/// and how far a model may be stepped in one call. The default is the operator's own command
/// line; the broker builds every session's source with its untrusted policy (PROTOCOL.md §9).
struct SourcePolicy {
  FileAccess files;
  double max_catch_up = 600.0;  ///< [s] of simulated time one advance_to may step a model; a
                                ///< spec's own "max_catch_up" may only lower it
  std::size_t max_model_nodes = 500000;  ///< nodes of an FNPF grid (its step cost grows with them)
};

/// `depth` and `g` come from the client's scene; a spec that gives "depth" must agree with it.
WaveSourcePtr make_source(const nlohmann::json& spec, double depth, double g,
                          const std::string& path = "source", const SourcePolicy& policy = {});

}  // namespace wavebroker::waves
