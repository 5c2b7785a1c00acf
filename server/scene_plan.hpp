#pragma once
// `wavebroker plan --spec scene.json`: from the wave, the structure and an accuracy level, a
// proposal for the coupled run (the SPH domain and its resolution, buffers, gauges, the wave
// theory, the FNPF grid, the coupling step) and what it will cost, from this project's own
// measurements. "Model no more than a scene needs": the cheapest choice that the measurements say
// is good enough, with the reason for each choice in the output.
//
// Rules (each from a measured figure, docs/validation/two_way_and_full_flume.md):
//   theory     the cheapest of airy, stokes2, stokes3, stokes5, streamfunction that
//              waves::validity_warnings accepts (Ursell number, H/H_max); irregular seas: the
//              irregular source (linear superposition)
//   dp         accuracy "screening": min(H/5, a/5), "paper" (default): min(H/10, a/10), "fine":
//              min(H/20, a/20), a = the structure's smallest dimension (length, draft), rounded
//              down to divide the depth. Measured: the box's heave error RMS 0.021 m at H/5,
//              0.011 m at H/10 (the paper's dp); the empty flume's RMS eta error 0.039 H at H/5
//   domain     inlet 0.75 L before the structure's front face (the paper: 1.35 m = 0.68 L), outlet
//              1 L behind its back face plus, for a floating body, 1 L for its drift (measured
//              0.09-0.10 m/s: 1.3 m in 14 s); no structure: 2 L around the point of interest
//   buffers    8 layers (4 doubled the error, 16 was no better: flume sweep), gauges 8 dp inside
//              (1-4 dp cost up to 13 % of K_D)
//   FNPF       dx = L/40, dt = T/100, 9 sigma levels (the validated grid: height 0.998, phase
//              -0.9 % T), generation zone 2 L (as validated; 1 L gave 0.8 H at the SPH inlet)
//              ending 1 L before the inlet, absorption 3 L starting 2 L after the outlet
//   coupling   dt_c = T/120 (0.01 s at T = 1.2 s, as every run here); two-way only when the
//              structure takes energy out of the wave ("extracts_energy"), as the paper advises
//   accuracy   "screening" and "paper" promise K_D within 0.90-1.10 and an RMS eta error of at
//              most 0.06 H for the incident wave at the SPH gauges for kd >= 1.2 and H/H_max <=
//              0.45 (measured 0.93-1.02 and 0.038 H at H/5; running proposals,
//              scripts/plan_check.py: met at kd 1.30 and 1.37, missed at kd 0.86 with K_D 0.82 at
//              WG_out; scripts/stability_map.py --sph: K_D down to 0.80-0.87 at H/H_max 0.6);
//              elsewhere, and at "fine" (not measured), nothing
//   estimate   particles: fluid + bed (4 layers) + buffers (2 x 8 columns) + structure cells;
//              steps per simulated second 1.07 / (0.2 h / c0), c0 = 20 sqrt(g d), h = 2 dp
//              (measured 10,578 at dp = 0.01 m against 9,905 from the CFL alone); throughput
//              the spec's "throughput", by default 1.5 M particle-steps/s on 2 threads
//              (measured 1.46-1.62 M; on another day's machine 0.95-1.18 M at 4,494-28,188
//              particles: scripts/plan_check.py)
//
// Input (JSON, every key checked, unknown keys refused):
//   {"wave": {"H", "T", "depth"} or {"Hs", "Tp", "depth"},
//    "structure": {"x" [m, centre], "length" [m], "draft" [m], "floating": bool,
//                  "extracts_energy": bool}            (optional: an empty flume)
//    "x_interest": m (without a structure: where the waves matter; default 0),
//    "accuracy": "screening" | "paper" | "fine"  (default "paper"),
//    "duration": s simulated (default 20 T),
//    "throughput": particle-steps/s of the machine that will run it (default 1.5e6)}

#include <string>

#include <nlohmann/json.hpp>

namespace wavebroker::server {

/// The proposal (see the header for its keys). Throws InputError naming the key for bad input.
nlohmann::json plan_scene(const nlohmann::json& spec, double g = 9.81);

/// A few lines for people: the proposal in words.
std::string plan_summary(const nlohmann::json& plan);

}  // namespace wavebroker::server
