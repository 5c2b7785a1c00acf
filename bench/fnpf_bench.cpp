// FNPF model speed against the OceanWave3D anchor (issue: bundled FNPF model, "Speed").
//
// Case (shared/notes/oceanwave3d.md section 4): stream-function wave H = 0.1 m, T = 1.2 s in
// d = 0.4 m, 20 m flume, generation zone 0-4 m, absorption 14-20 m, 30 periods; accuracy at
// x = 9 m over the last 10: first-harmonic amplitude and phase against the target, mean
// zero-crossing height, mean level. Timed: the model's steps (construction excluded), one thread.
//
// Anchor, OceanWave3D on this 2-core machine (GMRES + LU of the 2nd-order linearised operator,
// 6th-order stencils, RK4): 10.7 ms per step at dx = 0.05 m, 9 levels (4,010 unknowns with its
// ghost layer), dt = 0.024 s; 30.4 ms at dx = 0.025 m, 13 levels (11,214), dt = 0.012 s; height
// 0.992 / 0.998 at x = 9 m, phase error 1.1 % / 0.9 % of T. (The note's own table has 12-13.5 and
// 35 ms under contention; the 10.7 and 30.4 are the uncontended figures.)
// In-run baselines: the direct sparse LU of the full operator every stage, and GMRES with a
// general sparse LU of the preconditioner in place of the block-tridiagonal one.
//
// Usage: bench_fnpf [all|anchor|scaling] | bench_fnpf one DX DT LEVELS [PERIODS]

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "wave_sources/fnpf/fnpf_source.hpp"
#include "wave_sources/source_factory.hpp"
#include "wave_theory/zero_crossing.hpp"

using namespace wavebroker::waves;

namespace {

struct Row {
  std::string name;
  double dx, dt;
  int levels;
  nlohmann::json solver = nlohmann::json::object();
  double periods = 30.0;
};

struct Result {
  int unknowns = 0;
  long steps = 0;
  double ms_per_step = 0.0, iterations = 0.0;
  double amplitude = 0.0, phase = 0.0, height = 0.0, mean_mm = 0.0;
};

Result run(const Row& r) {
  const double T = 1.2, x = 9.0, t_end = r.periods * T;
  const nlohmann::json target = {{"kind", "streamfunction"}, {"H", 0.1}, {"T", T}, {"N", 32}};
  nlohmann::json spec = {{"kind", "fnpf"},      {"length", 20.0}, {"dx", r.dx},
                         {"levels", r.levels},  {"dt", r.dt},     {"ramp", 2.0 * T},
                         {"generation", {{"x_begin", 0.0}, {"x_end", 4.0}}},
                         {"absorption", {{"x_begin", 14.0}, {"x_end", 20.0}}},
                         {"target", target}};
  if (!r.solver.empty()) spec["solver"] = r.solver;
  auto source = make_source(spec, 0.4, 9.81);
  auto exact = make_source(target, 0.4, 9.81);
  auto& model = dynamic_cast<fnpf::FnpfSource&>(*source).model();
  const int gauge = static_cast<int>(std::lround(x / r.dx));
  Result out;
  out.unknowns = model.grid().size();
  std::complex<double> h(0.0), ht(0.0);
  std::vector<double> series;
  double elapsed = 0.0;
  while (model.time() < t_end - 1e-9) {
    const auto t0 = std::chrono::steady_clock::now();
    model.step();
    elapsed += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double t = model.time();
    if (t < t_end - 10.0 * T - 1e-9) continue;
    const double e = model.eta()[gauge], et = exact->eta(x, t);
    const std::complex<double> c = std::polar(1.0, -2.0 * std::numbers::pi * t / T);
    h += e * c;
    ht += et * c;
    series.push_back(e);
  }
  out.steps = model.steps();
  out.ms_per_step = 1e3 * elapsed / out.steps;
  const auto& s = model.stats();
  out.iterations = s.solves > 0 ? static_cast<double>(s.iterations) / s.solves : 0.0;
  out.amplitude = std::abs(h) / std::abs(ht);
  out.phase = 100.0 * std::arg(h / ht) / (2.0 * std::numbers::pi);
  // Mean zero-up-crossing height, against the target's 0.1 m.
  double mean = 0.0;
  for (double e : series) mean += e;
  mean /= static_cast<double>(series.size());
  out.mean_mm = 1e3 * mean;
  ZeroUpCrossings crossings;  // about the series' own mean level
  for (double e : series) crossings.add(e - mean);
  out.height = crossings.mean_height() / 0.1;
  return out;
}

void print(const Row& r, const Result& o, double anchor_ms) {
  std::printf("| %s | %.4g | %d | %d | %.3g | %ld | %.2f | %.2f | %.3f | %.4f | %.4f | %+.2f | %+.2f | %s |\n",
              r.name.c_str(), r.dx, r.levels, o.unknowns, r.dt, o.steps, o.ms_per_step,
              o.iterations, 1e6 * o.ms_per_step / 1e3 / o.unknowns, o.amplitude, o.height, o.phase,
              o.mean_mm, anchor_ms > 0.0 ? (std::to_string(anchor_ms / o.ms_per_step).substr(0, 4) + "x").c_str() : "");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "all";
  std::printf("| run | dx [m] | levels | unknowns | dt [s] | steps | ms/step | GMRES it/solve | us/unknown/step | "
              "amp. ratio (1st harm.) | height ratio (zero-cross) | phase [%% T] | mean level [mm] | vs OceanWave3D |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  if (what == "all" || what == "anchor") {
    const nlohmann::json direct = {{"method", "direct"}}, sparse = {{"preconditioner_lu", "sparse"}};
    const std::vector<std::pair<Row, double>> rows = {
        {{"coarse (anchor grid)", 0.05, 0.024, 9}, 10.7},
        {{"coarse, dt = 0.012 s", 0.05, 0.012, 9}, 10.7},
        {{"coarse, sparse-LU preconditioner", 0.05, 0.024, 9, sparse}, 10.7},
        {{"coarse, direct LU every stage (1 period)", 0.05, 0.024, 9, direct, 1.0}, 10.7},
        {{"fine (anchor grid)", 0.025, 0.012, 13}, 30.4},
        {{"fine, dt = 0.024 s", 0.025, 0.024, 13}, 30.4}};
    for (const auto& [row, anchor] : rows) print(row, run(row), anchor);
  }
  if (what == "one" && argc >= 5) {  // one DX DT LEVELS [PERIODS]
    const Row row{"one", std::stod(argv[2]), std::stod(argv[3]), std::stoi(argv[4]),
                  nlohmann::json::object(), argc > 5 ? std::stod(argv[5]) : 30.0};
    print(row, run(row), 0.0);
  }
  if (what == "all" || what == "scaling") {
    std::vector<double> logn, logt;
    for (double dx : {0.1, 0.05, 0.025, 0.0125}) {
      const Row row{"scaling", dx, 0.024, 9, nlohmann::json::object(), 30.0};
      const Result o = run(row);
      print(row, o, 0.0);
      logn.push_back(std::log(o.unknowns));
      logt.push_back(std::log(o.ms_per_step));
    }
    double mn = 0, mt = 0;
    for (std::size_t i = 0; i < logn.size(); ++i) {
      mn += logn[i] / logn.size();
      mt += logt[i] / logn.size();
    }
    double num = 0, den = 0;
    for (std::size_t i = 0; i < logn.size(); ++i) {
      num += (logn[i] - mn) * (logt[i] - mt);
      den += (logn[i] - mn) * (logn[i] - mn);
    }
    std::printf("\nCost against unknowns (9 levels, dx 0.1 to 0.0125 m, 30 periods): log-log slope %.3f "
                "(1 = linear)\n", num / den);
  }
  return 0;
}
