#pragma once
// The sections of a case file, each read into its part of CaseSpec (read_case, case_file.cpp,
// calls them in order). Every reader checks its keys and fails with the key's path.

#include <string>

#include "common/json_fields.hpp"
#include "sph_client/case/case_file.hpp"

namespace wavebroker::sph::sections {

/// A shape of "geometry.fluid" (box, polygon) or of "geometry.walls" and "bodies" (also tank,
/// line).
Shape2 read_shape(const nlohmann::json& j, const std::string& where, bool fluid);

/// "geometry": origin, fluid regions, walls; c.geometry.dp must be set. Returns the fluid
/// regions' vertical extent [m] (the default depth behind c0).
double read_geometry(const JsonFields& root, CaseSpec& c);

/// The fluid regions against dp and the tanks: each must be at least two particles across and
/// lie inside a tank when the case has one (else its fluid falls away at the first step).
void check_fluid_regions(const GeometrySpec2& g);

/// "bodies" (shapes into c.geometry.bodies; a paddle file relative to base_dir).
void read_bodies(const JsonFields& root, const std::string& base_dir, CaseSpec& c);

/// "damping", "gauges", "domain" and "output".
void read_damping(const JsonFields& root, CaseSpec& c);
void read_gauges(const JsonFields& root, CaseSpec& c);
void read_domain(const JsonFields& root, CaseSpec& c);
void read_output(const JsonFields& root, CaseSpec& c);

/// "coupling": open boundaries fed by the broker (c.geometry.dp must be set).
void read_coupling(const JsonFields& root, CaseSpec& c);

}  // namespace wavebroker::sph::sections
