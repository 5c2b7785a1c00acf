#pragma once
// What the wavebroker command line reads before it starts: the default wave source, checked at
// start so that a bad one is refused with its reason instead of failing every session (JSON
// arguments: common/json_argument.hpp).

#include <string>

#include <nlohmann/json.hpp>

#include "common/json_argument.hpp"
#include "wave_sources/source_factory.hpp"

namespace wavebroker::server {

using wavebroker::json_argument;  // common/json_argument.hpp

/// Throws InputError ("--source: ...") unless some still-water depth of 0.1, 1, 10 or 100 m
/// accepts `spec` as a session's source (PROTOCOL.md §5.1.2: no "depth" key); the message is the
/// one for 1 m. Files are read as `sessions` allows (the broker's --data-dir); none is written.
void check_default_source(const nlohmann::json& spec, const waves::SourcePolicy& sessions, double g = 9.81);

}  // namespace wavebroker::server
