#pragma once
// `wavebroker plan --spec scene.json`: from the wave, the structure and an accuracy level, a
// proposal for the coupled run (the SPH domain and its resolution, buffers, gauges, the wave
// theory, the FNPF grid, the coupling step) and what it will cost. "Model no more than a scene
// needs": the cheapest choice that the runs behind docs/decisions.md (PL-1 to PL-9) found good
// enough, with the reason for each choice in the output.
//
// Rules (the figures behind each decision are in docs/decisions.md):
//   theory     the cheapest of airy, stokes2, stokes3, stokes5, streamfunction that
//              waves::validity_warnings accepts (Ursell number, H/H_max); irregular seas: the
//              irregular source (linear superposition)
//   dp         accuracy "screening": min(H/5, a/5), "paper" (default): min(H/10, a/10), "fine":
//              min(H/20, a/20), a = the structure's smallest dimension (length, draft), rounded
//              down to divide the depth
//   domain     inlet 0.75 L before the structure's front face, outlet 1 L behind its back face
//              plus, for a floating body, 1 L for its drift; no structure: 2 L around the point
//              of interest
//   buffers    8 layers; gauges WG_in / WG_out 8 dp inside the zones, and at least 0.4 d (the
//              zones' near field reaches a distance set by the flow, not by dp)
//   FNPF       dx = L/40, dt = T/100, 9 sigma levels, generation zone 2 L ending 1 L before the
//              inlet, absorption 3 L starting 2 L after the outlet
//   coupling   dt_c = T/120; two-way only when the structure takes energy out of the wave
//              ("extracts_energy"), as the paper advises
//   accuracy   "screening" and "paper" promise K_D within 0.90-1.10 and an RMS eta error of at
//              most 0.06 H for the incident wave at the SPH gauges where kd >= 1.2 and H/H_max <=
//              0.45, the range where run proposals met it (docs/results/plan_check.md);
//              elsewhere, and at "fine", nothing
//   estimate   particles: fluid + bed (4 layers) + buffers (2 x 8 columns) + structure cells;
//              steps per simulated second 1.07 / (0.2 h / c0), c0 = 20 sqrt(g d), h = 2 dp (the
//              factor: the variable step's mean against the CFL estimate); throughput the
//              spec's "throughput" [particle-steps/s], by default kDefaultThroughput
//
// Input (JSON, every key checked, unknown keys refused):
//   {"wave": {"H", "T", "depth"} or {"Hs", "Tp", "depth"},
//    "structure": {"x" [m, centre], "length" [m], "draft" [m], "floating": bool,
//                  "extracts_energy": bool}            (optional: an empty flume)
//    "x_interest": m (without a structure: where the waves matter; default 0),
//    "accuracy": "screening" | "paper" | "fine"  (default "paper"),
//    "duration": s simulated (default 20 T),
//    "throughput": particle-steps/s of the machine that will run it (default 1.5e6, 2 threads)}

#include <string>

#include <nlohmann/json.hpp>

namespace wavebroker::server {

/// [particle-steps/s] the default throughput: 2 threads of a 2-core workstation (decisions.md PL-8).
inline constexpr double kDefaultThroughput = 1.5e6;

/// The proposal (see the header for its keys). Throws InputError naming the key for bad input.
nlohmann::json plan_scene(const nlohmann::json& spec, double g = 9.81);

/// A few lines for people: the proposal in words.
std::string plan_summary(const nlohmann::json& plan);

}  // namespace wavebroker::server
