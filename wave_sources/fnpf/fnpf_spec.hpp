#pragma once
// Reads a "fnpf" wave-source spec (keys in docs/wave_sources.md) into the model's settings and
// builds the source, the nested "target" spec with it (any other source kind).

#include "common/json_fields.hpp"
#include "wave_sources/source_factory.hpp"
#include "wave_sources/wave_source.hpp"

namespace wavebroker::waves::fnpf {

/// The record file and the nested target are opened under `policy`; "max_catch_up" at most
/// policy.max_catch_up.
WaveSourcePtr make_fnpf(const JsonFields& f, double depth, double g, const SourcePolicy& policy);

}  // namespace wavebroker::waves::fnpf
