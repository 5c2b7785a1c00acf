// The coupled SPH flume end to end, the long e2e test (label "long"): the real SPH solver with
// an inlet and an outlet fed by the broker's default wave, as two processes.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "e2e/two_processes.hpp"
#include "support/csv_table.hpp"

namespace wavebroker {
namespace {

using namespace e2e;

// RMS of eta - target at gauge `name` over t_wg in [t0, t1], from the client's gauges.csv.
double rms_error(const std::string& csv, const std::string& name, double t0, double t1, int* n) {
  const auto table = testing_support::read_csv_table(csv);
  const std::size_t t = table.index("t_wg"), e = table.index("eta_" + name),
                    g = table.index("target_" + name);
  EXPECT_EQ(table.unit("eta_" + name), "m");
  double sum = 0.0;
  *n = 0;
  for (const auto& r : table.rows) {
    if (!(r[t] >= t0 && r[t] <= t1) || std::isnan(r[e])) continue;
    sum += (r[e] - r[g]) * (r[e] - r[g]);
    ++*n;
  }
  return *n ? std::sqrt(sum / *n) : NAN;
}

// The coupled SPH flume end to end (the open-boundary issue): the real SPH solver with an inlet
// and an outlet fed by the broker's default wave (Stokes 5th, H = 0.1 m, T = 1.2 s, d = 0.4 m,
// 2-period ramp) with active absorption, a 2 m domain (one wavelength) at a coarse dp = 0.025 m
// (H/dp = 4), 5 s, with the default physics. The gauges must
// follow the target wave once it has arrived.
TEST_F(TwoProcesses, CoupledSphFlumeFollowsTheTargetWave) {
  start_broker();
  const std::string case_path = (dir / "flume.json").string();
  {
    std::ofstream f(case_path);
    f << R"({"name": "flume_e2e", "dp": 0.025,
      "time": {"t_end": 5.0},
      "geometry": {"fluid": [{"shape": "box", "lower": [0, 0], "upper": [2, 0.4]}],
                   "walls": [{"shape": "line", "points": [[-0.4, 0], [2.4, 0]], "layers": 4}]},
      "coupling": {"depth": 0.4, "inlet_x": 0, "outlet_x": 2, "dt": 0.01, "gauges_x": [1.0],
                   "absorption": true},
      "output": {"gauges_every": 0.02, "diagnostics_every": 0.1, "progress_every": 0}})";
  }
  const fs::path out = dir / "out";
  const std::string log = (dir / "client.log").string();
  EXPECT_EQ(run_to_file({SPH_CLIENT_EXE, "--case", case_path, "--out", out.string(), "--port",
                         std::to_string(port), "--log-level", "info"},
                        log, true),
            0);
  // Once per period of the source (T = 1.2 s) the client logs its fluid balance; nothing lost.
  // The run folder keeps the client's log too.
  const std::string text = slurp(log);
  EXPECT_EQ(slurp((out / "client.log").string()), text.substr(text.size() - slurp((out / "client.log").string()).size()));
  EXPECT_NE(slurp((out / "client.log").string()).find("done: t = 5.0000 s"), std::string::npos);
  std::size_t balances = 0;
  for (std::size_t at = text.find("balance at t = "); at != std::string::npos;
       at = text.find("balance at t = ", at + 1)) {
    ++balances;
    const std::string line = text.substr(at, text.find('\n', at) - at);
    EXPECT_NE(line.find("lost 0, left the domain 0"), std::string::npos) << line;
  }
  EXPECT_EQ(balances, 4u) << text;  // t = 1.2, 2.4, 3.6, 4.8 s
  // Tolerances: measured 0.098 H at WG_in, 0.061 H at x = 1 m, 0.071 H at WG_out with the default
  // physics (the run is deterministic: the solver is bit-identical across thread counts); about
  // twice that.
  constexpr double kH = 0.1, TOL_IN = 0.2, TOL_MID = 0.15;
  int n_in = 0, n_mid = 0, n_out = 0;
  const std::string csv = (out / "gauges.csv").string();
  // The ramp ends at 2.4 s; the wave reaches x = 1 m about 0.8 s later (group velocity).
  const double in = rms_error(csv, "WG_in", 3.4, 5.0, &n_in);
  const double mid = rms_error(csv, "G1", 3.4, 5.0, &n_mid);
  const double wg_out = rms_error(csv, "WG_out", 3.4, 5.0, &n_out);
  std::printf("coupled flume, RMS(eta - target) / H over 3.4-5 s: WG_in %.3f (%d), x = 1 m %.3f "
              "(%d), WG_out %.3f (%d)\n", in / kH, n_in, mid / kH, n_mid, wg_out / kH, n_out);
  EXPECT_GT(n_in, 50);
  EXPECT_GT(n_mid, 50);
  EXPECT_LT(in, TOL_IN * kH);
  EXPECT_LT(mid, TOL_MID * kH);
  EXPECT_LT(wg_out, TOL_MID * kH);
  // The broker's record has the live checks and the absorption corrections.
  kill(broker, SIGTERM);
  EXPECT_EQ(wait_exit(broker), 0);
  broker = -1;
  H5::H5File f(record.string(), H5F_ACC_RDONLY);
  EXPECT_TRUE(f.nameExists("session_000001/checks"));
  EXPECT_TRUE(f.nameExists("session_000001/du_in"));
}

}  // namespace
}  // namespace wavebroker
