// The FNPF model against analytic solutions (still water, the linear standing wave with its
// observed orders in dx and dt), against the stream-function wave in the 20 m flume of the
// OceanWave3D anchor (docs/results/fnpf.md), its spec errors and the two-way blending hook.
#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <unistd.h>

#include <H5Cpp.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "wave_sources/fnpf/fd_stencil.hpp"
#include "wave_sources/fnpf/fnpf_model.hpp"
#include "wave_sources/fnpf/fnpf_source.hpp"
#include "wave_sources/source_factory.hpp"
#include "wave_theory/zero_crossing.hpp"

using namespace wavebroker;
using namespace wavebroker::waves;
using namespace wavebroker::waves::fnpf;
using ::testing::HasSubstr;

namespace {

FnpfSettings basin(int nx, int nz, double length, double depth) {
  FnpfSettings s;
  s.grid.length = length;
  s.grid.nx = nx;
  s.grid.nz = nz;
  s.grid.clustered = false;
  s.grid.width = 7;
  s.bathymetry.x = {0.0};
  s.bathymetry.h = {depth};
  return s;
}

/// Linear standing wave eta = a cos(k x) cos(omega t) in a closed basin of one wavelength:
/// RMS error of eta over the basin at t = 5T/4, relative to a. (At whole periods eta is at its
/// maximum, where a phase error enters only squared; at 5T/4 it enters linearly.)
double standing_wave_error(int nx, int nz, int steps_per_period) {
  const double length = 2.0, depth = 0.4, g = 9.81, a = 0.01;
  const double k = 2.0 * std::numbers::pi / length;
  const double omega = std::sqrt(g * k * std::tanh(k * depth));
  const double period = 2.0 * std::numbers::pi / omega;
  FnpfSettings s = basin(nx, nz, length, depth);
  s.linear = true;
  s.dt = period / steps_per_period;
  FnpfModel m(s, nullptr);
  std::vector<double> eta(nx), phi(nx, 0.0);
  for (int i = 0; i < nx; ++i) eta[i] = a * std::cos(k * m.grid().x[i]);
  m.set_state(eta, phi, 0.0);
  for (int n = 0; n < steps_per_period * 5 / 4; ++n) m.step();
  double e2 = 0.0;
  for (int i = 0; i < nx; ++i) e2 += std::pow(m.eta()[i], 2);  // exact: 0
  return std::sqrt(e2 / nx) / a;
}

}  // namespace

TEST(FnpfModel, StillWaterOverASlopingBedStaysStillFor1000Steps) {
  FnpfSettings s = basin(81, 9, 8.0, 0.4);
  s.grid.clustered = true;
  s.bathymetry.x = {2.0, 6.0};
  s.bathymetry.h = {0.4, 0.15};
  s.dt = 0.02;
  FnpfModel m(s, nullptr);
  // A uniform potential is still water too: the solver must return phi = 1 everywhere and the
  // stepping must keep it. (Every consistent operator annihilates a constant, so this does not
  // test the bed condition's coefficients: BedConditionOnASlope does.)
  const std::vector<double> eta(81, 0.0), phi(81, 1.0);
  m.set_state(eta, phi, 0.0);
  for (int n = 0; n < 1000; ++n) m.step();
  double eta_max = 0.0, phi_dev = 0.0;
  for (int i = 0; i < 81; ++i) {
    eta_max = std::max(eta_max, std::abs(m.eta()[i]));
    phi_dev = std::max(phi_dev, std::abs(m.phi_surface()[i] - 1.0));
  }
  EXPECT_LT(eta_max, 1e-10);  // [m] round-off over 1000 steps and 4000 solves
  EXPECT_LT(phi_dev, 1e-9);
  std::vector<double> u, w;
  m.velocities(u, w);
  for (std::size_t p = 0; p < u.size(); ++p) {
    ASSERT_LT(std::abs(u[p]), 1e-11);
    ASSERT_LT(std::abs(w[p]), 1e-11);
  }
}

TEST(FnpfModel, BedConditionOnASlopeHoldsForAnExactSolution) {
  // phi = x^2 - z^2 solves Laplace's equation, and over the bed h(x) = c / x its bed condition
  // phi_z + h_x phi_x = 2h - 2x c/x^2 = 0 holds too. The discrete operator applied to its nodal
  // values must vanish on interior and bed rows (away from the mirrored wall columns) to the
  // stencils' truncation error; a wrong bed coefficient leaves an O(1) residual.
  const double c = 0.4;
  FnpfSettings s = basin(41, 13, 1.0, 0.4);
  s.grid.x0 = 1.0;
  s.grid.clustered = true;
  for (int i = 0; i < 41; ++i) {
    s.bathymetry.x.push_back(1.0 + 0.025 * i);
    s.bathymetry.h.push_back(c / (1.0 + 0.025 * i));
  }
  s.bathymetry.x.erase(s.bathymetry.x.begin());  // basin() had put a single flat point first
  s.bathymetry.h.erase(s.bathymetry.h.begin());
  const SigmaGrid g = make_sigma_grid(s.grid, s.bathymetry);
  const std::vector<double> zero(41, 0.0);
  const LaplaceCoefficients coef = laplace_coefficients(g, zero, zero, zero);
  std::vector<double> phi(g.size()), out(g.size()), scratch;
  for (int i = 0; i < 41; ++i) {
    for (int k = 0; k < g.nz(); ++k) {
      const double z = g.sigma[k] * g.h[i] - g.h[i];
      phi[g.node(i, k)] = g.x[i] * g.x[i] - z * z;
    }
  }
  apply_laplace(g, g.high, coef, phi.data(), out.data(), scratch);
  double interior = 0.0, bed = 0.0;
  for (int i = 4; i < 37; ++i) {
    bed = std::max(bed, std::abs(out[g.node(i, 0)]));
    for (int k = 1; k < g.nz() - 1; ++k) interior = std::max(interior, std::abs(out[g.node(i, k)]));
  }
  EXPECT_LT(interior, 1e-7);  // measured 5.8e-9, against |phi_xx| = |phi_zz| = 2
  EXPECT_LT(bed, 1e-7);       // measured 4.8e-9, against |phi_z| = 2h ~ 0.5
  std::ostringstream r;
  r << interior << " " << bed;
  RecordProperty("residuals", r.str());
}

TEST(FnpfModel, StandingWaveConvergesAtTheDesignOrderInDx) {
  // 21 uniform levels and 400 steps per period keep the sigma and time errors below the x error.
  const double e1 = standing_wave_error(11, 21, 400), e2 = standing_wave_error(21, 21, 400);
  const double order = std::log2(e1 / e2);
  EXPECT_NEAR(order, 6.0, 0.5) << "errors " << e1 << " " << e2;
  RecordProperty("errors", std::to_string(e1) + " " + std::to_string(e2));
  EXPECT_LT(e2, 1e-4);
}

TEST(FnpfModel, StandingWaveConvergesAtFourthOrderInDt) {
  const double e1 = standing_wave_error(41, 21, 12), e2 = standing_wave_error(41, 21, 24);
  const double order = std::log2(e1 / e2);
  EXPECT_NEAR(order, 4.0, 0.5) << "errors " << e1 << " " << e2;
  RecordProperty("errors", std::to_string(e1) + " " + std::to_string(e2));
}

TEST(FnpfModel, StandingWavePeriodMatchesTheDispersionRelation) {
  // Nonlinear model, small amplitude (ka = 0.016): the first return of eta(0) to its maximum.
  const double length = 2.0, depth = 0.4, g = 9.81, a = 0.005;
  const double k = 2.0 * std::numbers::pi / length;
  const double period = 2.0 * std::numbers::pi / std::sqrt(g * k * std::tanh(k * depth));
  FnpfSettings s = basin(41, 9, length, depth);
  s.grid.clustered = true;
  s.dt = period / 100.0;
  FnpfModel m(s, nullptr);
  std::vector<double> eta(41), phi(41, 0.0);
  for (int i = 0; i < 41; ++i) eta[i] = a * std::cos(k * m.grid().x[i]);
  m.set_state(eta, phi, 0.0);
  std::vector<double> series;
  for (int n = 0; n <= 130; ++n) {
    series.push_back(m.eta()[0]);
    m.step();
  }
  // Peak near n = 100, refined by a parabola through three samples.
  int best = 80;
  for (int n = 80; n < 120; ++n) if (series[n] > series[best]) best = n;
  const double y0 = series[best - 1], y1 = series[best], y2 = series[best + 1];
  const double shift = 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2);
  const double measured = (best + shift) * s.dt;
  EXPECT_NEAR(measured / period, 1.0, 1e-3);
  // (eta(0) itself returns 2.3 % above a: the bound second harmonic of a nonlinear standing
  // wave started from a linear profile, ka = 0.016, not a loss or gain.)
}

namespace {

nlohmann::json flume_spec() {
  return {{"kind", "fnpf"},
          {"length", 20.0},
          {"dx", 0.05},
          {"levels", 9},
          {"dt", 0.024},
          {"generation", {{"x_begin", 0.0}, {"x_end", 4.0}}},
          {"absorption", {{"x_begin", 14.0}, {"x_end", 20.0}}},
          {"ramp", 2.4},
          {"target", {{"kind", "streamfunction"}, {"H", 0.1}, {"T", 1.2}, {"N", 32}}}};
}

/// The InputError message make_source gives for `spec`, or "no error".
std::string spec_error(const nlohmann::json& spec) {
  try {
    make_source(spec, 0.4, 9.81);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

/// At x = 9 m over the last 10 of 30 periods: first-harmonic amplitude ratio, its phase error
/// [T], the mean zero-crossing height ratio, the mean level [m], and u under the crest: at each of
/// `levels`, the mean over the 10 periods of each period's largest u, against the target's.
/// (The largest over all 10 is 2 % higher: the wave heights vary by about 1.5 % from one wave to
/// the next.)
struct FlumeFigures {
  double amplitude = 0.0, phase = 0.0, height = 0.0, mean = 0.0, iterations = 0.0;
  std::vector<double> levels = {-0.35, -0.2, -0.1, 0.0}, u_ratio;
};

FlumeFigures measure_flume(const nlohmann::json& spec) {
  auto source = make_source(spec, 0.4, 9.81);
  auto target = make_source(spec["target"], 0.4, 9.81);
  const double T = 1.2, dt = spec["dt"].get<double>(), x = 9.0;
  FlumeFigures out;
  std::complex<double> h1(0.0), h1t(0.0);
  std::vector<double> series, series_t;
  const std::size_t nl = out.levels.size();
  std::vector<double> u_max(10 * nl, 0.0), u_max_target(10 * nl, 0.0);  // [period][level]
  const int steps = static_cast<int>(std::lround(36.0 / dt));
  for (int n = 0; n <= steps; ++n) {
    const double t = n * dt;
    source->advance_to(t);
    if (t < 24.0 - 1e-9) continue;
    const double e = source->eta(x, t), et = target->eta(x, t);
    const std::complex<double> c = std::polar(1.0, -2.0 * std::numbers::pi * t / T);
    h1 += e * c;
    h1t += et * c;
    series.push_back(e);
    series_t.push_back(et);
    const auto p = static_cast<std::size_t>(std::min(9.0, std::floor((t - 24.0 + 1e-9) / T)));
    for (std::size_t j = 0; j < nl; ++j) {
      const double z = out.levels[j];
      double& um = u_max[p * nl + j];
      double& ut = u_max_target[p * nl + j];
      if (z <= e) um = std::max(um, source->u(x, z, t));
      if (z <= et) ut = std::max(ut, target->u(x, z, t));
    }
  }
  auto height = [](const std::vector<double>& y) {  // mean zero-up-crossing height
    double m = 0.0;
    for (double v : y) m += v / static_cast<double>(y.size());
    ZeroUpCrossings c;  // about the series' own mean level
    for (double v : y) c.add(v - m);
    return c.mean_height();
  };
  out.amplitude = std::abs(h1) / std::abs(h1t);
  out.phase = std::arg(h1 / h1t) / (2.0 * std::numbers::pi);
  out.height = height(series) / height(series_t);
  for (double e : series) out.mean += e / static_cast<double>(series.size());
  for (std::size_t j = 0; j < nl; ++j) {
    double a = 0.0, b = 0.0;
    for (std::size_t p = 0; p < 10; ++p) {
      a += u_max[p * nl + j];
      b += u_max_target[p * nl + j];
    }
    out.u_ratio.push_back(a / b);
  }
  out.iterations = source->describe()["iterations_per_solve"].get<double>();
  return out;
}

TEST(FnpfFlume, StreamFunctionWaveAtNineMetresIsAsAccurateAsOceanWave3D) {
  // The OceanWave3D anchor (shared notes): same flume, grid and dt (0.024 s); at x = 9 m over the
  // last 10 of 30 periods it kept 0.990 of the first-harmonic amplitude and 0.992 of the height
  // with a phase error of 1.1 % of T and u under the crest within -1.2..+2.3 %. Asserted: no
  // worse (measured 0.990, 0.992, -1.10 %, u within 2.3 %).
  const FlumeFigures f = measure_flume(flume_spec());
  EXPECT_NEAR(f.amplitude, 1.0, 0.012);
  EXPECT_NEAR(f.height, 1.0, 0.008);
  EXPECT_LT(std::abs(f.phase), 0.012);
  EXPECT_LT(std::abs(f.mean), 1.5e-3);  // [m] mean level (OceanWave3D: -1.1..-1.3 mm)
  for (std::size_t j = 0; j < f.levels.size(); ++j) {
    EXPECT_NEAR(f.u_ratio[j], 1.0, 0.023) << "z = " << f.levels[j];
  }
  EXPECT_LT(f.iterations, 12.0);
  RecordProperty("amplitude_ratio", std::to_string(f.amplitude));
  RecordProperty("phase_error_T", std::to_string(f.phase));
}

TEST(FnpfFlume, TheExampleSpecMeetsTheIssueTargetsAtNineMetres) {
  // examples/fnpf_flume/fnpf.json (dt = 0.012 s): the issue's targets at x = 9 m over the last
  // 10 of 30 periods: height within 1 %, phase error under 1 % of T, u under the crest within
  // 2 % (measured 0.9985, -0.88 %, -1.2..-0.3 %; the mean-level drift and the reflection are
  // on docs/results/fnpf.md).
  std::ifstream in(std::string(WAVEBROKER_ROOT_DIR) + "/examples/fnpf_flume/fnpf.json");
  ASSERT_TRUE(in) << "examples/fnpf_flume/fnpf.json";
  const FlumeFigures f = measure_flume(nlohmann::json::parse(in));
  EXPECT_NEAR(f.height, 1.0, 0.01);
  EXPECT_LT(std::abs(f.phase), 0.01);
  for (std::size_t j = 0; j < f.levels.size(); ++j) {
    EXPECT_NEAR(f.u_ratio[j], 1.0, 0.02) << "z = " << f.levels[j];
  }
  RecordProperty("height_ratio", std::to_string(f.height));
  RecordProperty("phase_error_T", std::to_string(f.phase));
}

TEST(FnpfSpec, RefusesWhatTheModelCannotRunNamingTheKey) {
  nlohmann::json s = flume_spec();
  s["target"]["current"] = "mass_transport";
  EXPECT_THAT(spec_error(s), HasSubstr("source.target: \"current\": \"mass_transport\""));
  s = flume_spec();
  s["dx"] = 0.03;
  EXPECT_THAT(spec_error(s), HasSubstr("source.dx: must divide the length"));
  s = flume_spec();
  s["absorption"]["x_end"] = 25.0;
  EXPECT_THAT(spec_error(s), HasSubstr("source.absorption.x_end: the zone must lie inside"));
  s = flume_spec();
  s.erase("target");
  EXPECT_THAT(spec_error(s), HasSubstr("give both or neither"));
  s = flume_spec();
  s["bathymetry"] = {{"kind", "slope"}, {"x0", 2.0}, {"x1", 10.0}, {"h1", 0.2}};
  EXPECT_THAT(spec_error(s), HasSubstr("source.generation: the bed must be flat"));
  s = flume_spec();
  s["order"] = 5;
  EXPECT_THAT(spec_error(s), HasSubstr("source.order: must be even"));
  s = flume_spec();
  s["levels"] = 2;
  EXPECT_THAT(spec_error(s), HasSubstr("source.levels"));
  s = flume_spec();
  s["target"] = {{"kind", "fnpf"}};
  EXPECT_THAT(spec_error(s), HasSubstr("source.target: cannot itself be \"fnpf\""));
  s = flume_spec();
  s["solver"] = {{"method", "multigrid"}};
  EXPECT_THAT(spec_error(s), HasSubstr("source.solver.method"));
  s = flume_spec();
  s["generation"] = {{"x_begin", 0.0}, {"x_end", 0.1}};
  EXPECT_THAT(spec_error(s), HasSubstr("source.generation: the zone must span at least 4 columns"));
  s = flume_spec();
  s["absorption"] = {{"x_begin", 3.0}, {"x_end", 20.0}};
  EXPECT_THAT(spec_error(s), HasSubstr("source.absorption: overlaps the generation zone"));
  s = flume_spec();
  s["generation"] = {{"x_begin", 0.0}, {"x_end", 18.0}};
  s.erase("absorption");
  s["bathymetry"] = {{"kind", "beji_battjes"}};
  EXPECT_THAT(spec_error(s), HasSubstr("source.generation: the bed must be flat"));  // bar inside
  s = flume_spec();
  s["dt"] = 1e-9;
  EXPECT_THAT(spec_error(s), HasSubstr("source.dt"));
  s = flume_spec();
  s["dx"] = 0.0002;  // 100,000 cells
  EXPECT_THAT(spec_error(s), HasSubstr("source.dx: must divide the length"));
  s = flume_spec();
  s["nx"] = 40001;
  s.erase("dx");
  s["levels"] = 13;
  EXPECT_THAT(spec_error(s), HasSubstr("source.levels: the grid has 520013 nodes, more than the 500000"));
  s = flume_spec();
  s["bathymetry"] = {{"kind", "table"}, {"x", {0.0, 5.0, 4.0}}, {"h", {0.4, 0.3, 0.2}}};
  EXPECT_THAT(spec_error(s), HasSubstr("source.bathymetry.x: must be finite and strictly increasing"));
}

TEST(FnpfSource, InterpolatesTheNodesAndOnlyStepsForward) {
  auto source = make_source(flume_spec(), 0.4, 9.81);
  auto& fnpf = dynamic_cast<FnpfSource&>(*source);
  source->advance_to(6.0);
  const FnpfModel& m = fnpf.model();
  // The newest stored level is the model's current state: at a node and at that time the source
  // returns the node's value.
  const double t = m.time();
  const int i = 180;  // x = 9 m
  EXPECT_NEAR(source->eta(9.0, t), m.eta()[i], 1e-14);
  // Between nodes, at a stored level: the 7-column Lagrange interpolant of the nodes, exactly.
  {
    const double xq = 9.013;
    std::vector<double> nodes, values;
    for (int j = 177; j <= 183; ++j) {
      nodes.push_back(m.grid().x[j]);
      values.push_back(m.eta()[j]);
    }
    const auto w = fd_weights(xq, nodes, 0);
    double expected = 0.0;
    for (int j = 0; j < 7; ++j) expected += w[j] * values[j];
    EXPECT_NEAR(source->eta(xq, t), expected, 1e-14);
  }
  const double x = 9.013, tm = 6.005;
  const double e = source->eta(x, tm);
  // u_profile equals u() level by level, clamps above the surface and counts those levels.
  const std::vector<double> z = {-0.39, -0.2, 0.0, e + 0.01};
  std::vector<double> u(z.size());
  const std::size_t above = source->u_profile(x, z, tm, u);
  EXPECT_EQ(above, static_cast<std::size_t>(std::count_if(z.begin(), z.end(), [&](double v) { return v > e; })));
  for (std::size_t q = 0; q + 1 < z.size(); ++q) {
    if (z[q] <= e) {
      EXPECT_NEAR(u[q], source->u(x, z[q], tm), 1e-14);
    }
  }
  EXPECT_NEAR(u.back(), source->u(x, e, tm), 1e-14);
  EXPECT_THROW(source->eta(21.0, tm), std::domain_error);
  EXPECT_THROW(source->u(x, e + 0.01, tm), std::domain_error);
  EXPECT_THROW(source->eta(x, 1.0), std::domain_error);  // before the stored levels
  const nlohmann::json d = source->describe();
  EXPECT_EQ(d["kind"], "fnpf");
  EXPECT_EQ(d["nx"], 401);
  EXPECT_NEAR(d["T"].get<double>(), 1.2, 1e-12);
  EXPECT_GT(d["laplace_solves"].get<long>(), 0);
}

TEST(FnpfTwoWay, BlendsTheExternalSurfaceWithTheRelaxationFunctionAndLeavesTheMask) {
  // Synthetic external surface: the model's own eta raised by 1 cm over [8, 12] m, ramp B = 1 m,
  // mask [9.5, 10.5] m. Expected change f * 1 cm, f = ((x - 8)/B)^3.5 rising, 1 inside, falling,
  // and falling the same way towards the mask.
  auto source = make_source(flume_spec(), 0.4, 9.81);
  FnpfModel& m = dynamic_cast<FnpfSource&>(*source).model();
  source->advance_to(6.0);
  const std::vector<double> before(m.eta().begin(), m.eta().end());
  std::vector<double> xs, ext;
  for (int i = 0; i < m.grid().nx(); ++i) {
    if (m.grid().x[i] < 7.9 || m.grid().x[i] > 12.1) continue;
    xs.push_back(m.grid().x[i]);
    ext.push_back(before[i] + 0.01);
  }
  const SurfaceBlend b{8.0, 12.0, 1.0, 9.5, 10.5};
  const double largest = m.blend_surface(b, xs, ext);
  // The largest f is halfway between an end and the mask, 0.75 m from both: 0.75^3.5.
  EXPECT_NEAR(largest, 0.01 * std::pow(0.75, 3.5), 1e-12);
  for (int i = 0; i < m.grid().nx(); ++i) {
    const double x = m.grid().x[i], change = m.eta()[i] - before[i];
    double f = 0.0;
    if (x >= 8.0 && x <= 12.0 && !(x >= 9.5 && x <= 10.5)) {
      const double edge = std::min({x - 8.0, 12.0 - x, x < 9.5 ? 9.5 - x : x - 10.5});
      f = edge >= 1.0 ? 1.0 : std::pow(edge, 3.5);
    }
    ASSERT_NEAR(change, 0.01 * f, 1e-12) << "x = " << x;
  }
  // The model runs on from the blended surface (phi_s untouched): 2 periods, finite and bounded.
  for (int n = 0; n < 100; ++n) m.step();
  for (double e : m.eta()) ASSERT_LT(std::abs(e), 0.1);
  EXPECT_THROW(m.blend_surface({8.0, 12.0, 3.0, 0.0, 0.0}, xs, ext), std::invalid_argument);
  // Nudging: a strength s takes s f of the difference; it must lie in (0, 1].
  const std::vector<double> now(m.eta().begin(), m.eta().end());
  for (std::size_t j = 0; j < xs.size(); ++j) ext[j] = now[static_cast<std::size_t>(std::lround((xs[j] - m.grid().x[0]) / m.grid().dx))] + 0.01;
  m.blend_surface({8.0, 12.0, 1.0, 9.5, 10.5, 0.25}, xs, ext);
  const int mid = static_cast<int>(std::lround((8.75 - m.grid().x[0]) / m.grid().dx));
  EXPECT_NEAR(m.eta()[mid] - now[mid], 0.25 * 0.01 * std::pow(0.75, 3.5), 1e-12);
  EXPECT_THROW(m.blend_surface({8.0, 12.0, 1.0, 9.5, 10.5, 0.0}, xs, ext), std::invalid_argument);
  EXPECT_THROW(m.blend_surface({8.0, 12.0, 1.0, 9.5, 10.5, 1.5}, xs, ext), std::invalid_argument);
}

TEST(FnpfFlume, LinearShoalingOverAMildSlopeFollowsGreensLaw) {
  // Airy H = 0.01 m, T = 1.5 s from 0.4 m up a 1:100 slope to 0.2 m (x = 10..30 m): the
  // first-harmonic amplitude on the shallow flat against the linear shoaling coefficient
  // K_s = sqrt(cg(0.4) / cg(0.2)) = 1.0844, each side the mean of three gauges half a
  // wavelength apart (the ripple of the ~1.5 % reflection).
  const double T = 1.5, dt = T / 40.0, omega = 2.0 * std::numbers::pi / T;
  const nlohmann::json spec = {
      {"kind", "fnpf"}, {"length", 40.0}, {"dx", 0.1}, {"levels", 9}, {"dt", dt},
      {"bathymetry", {{"kind", "slope"}, {"x0", 10.0}, {"x1", 30.0}, {"h1", 0.2}}},
      {"generation", {{"x_begin", 0.0}, {"x_end", 6.0}}},
      {"absorption", {{"x_begin", 32.0}, {"x_end", 40.0}}},
      {"target", {{"kind", "airy"}, {"H", 0.01}, {"T", T}}}};
  auto source = make_source(spec, 0.4, 9.81);
  const std::vector<double> deep = {7.0, 7.6, 8.2}, shallow = {30.0, 30.6, 31.2};
  std::vector<std::complex<double>> a(6, 0.0);
  for (int n = 0; n < static_cast<int>(std::lround(60.0 / dt)); ++n) {  // t in [40.5, 60): 13 T
    const double t = n * dt;
    source->advance_to(t);
    if (t < 40.5 - 1e-9) continue;
    const std::complex<double> c = std::polar(1.0, -omega * t);
    for (int j = 0; j < 3; ++j) {
      a[j] += source->eta(deep[j], t) * c;
      a[3 + j] += source->eta(shallow[j], t) * c;
    }
  }
  const double a_deep = (std::abs(a[0]) + std::abs(a[1]) + std::abs(a[2])) / 3.0;
  const double a_shallow = (std::abs(a[3]) + std::abs(a[4]) + std::abs(a[5])) / 3.0;
  auto cg = [&](double h) {
    double k = omega * omega / 9.81;
    for (int i = 0; i < 50; ++i) {
      k -= (9.81 * k * std::tanh(k * h) - omega * omega) /
           (9.81 * std::tanh(k * h) + 9.81 * k * h / std::pow(std::cosh(k * h), 2));
    }
    return 0.5 * omega / k * (1.0 + 2.0 * k * h / std::sinh(2.0 * k * h));
  };
  const double ks = std::sqrt(cg(0.4) / cg(0.2));
  EXPECT_NEAR(ks, 1.0844, 1e-3);
  EXPECT_NEAR(a_shallow / a_deep / ks, 1.0, 0.01);
  RecordProperty("shoaling_ratio", std::to_string(a_shallow / a_deep / ks));
}

namespace {

/// A standing wave of amplitude a in a 2 m basin, 10 periods, breaking filter at beta (0: off).
struct SteepRun {
  LaplaceStats stats;
  std::vector<double> eta;
};

SteepRun steep_standing_wave(double a, double beta) {
  FnpfSettings s = basin(81, 9, 2.0, 0.4);
  s.grid.clustered = true;
  s.breaking.beta = beta;
  const double k = std::numbers::pi;
  s.dt = 2.0 * std::numbers::pi / std::sqrt(9.81 * k * std::tanh(k * 0.4)) / 100.0;
  FnpfModel m(s, nullptr);
  std::vector<double> eta(81), phi(81, 0.0);
  for (int i = 0; i < 81; ++i) eta[i] = a * std::cos(k * m.grid().x[i]);
  m.set_state(eta, phi, 0.0);
  for (int n = 0; n < 1000; ++n) m.step();
  return {m.stats(), {m.eta().begin(), m.eta().end()}};
}

}  // namespace

TEST(FnpfBreakingFilter, SmoothsOnlyAroundTheNodesThatAccelerateDownFasterThanBetaG) {
  const int n = 41;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = 0.05 * i;
  const Stencils dx = make_mirrored_stencils(x, 7, 1);
  std::vector<double> w_prev(n, 0.0), w_now(n, 0.0), u(n, 0.0), eta(n), phi(n), scratch;
  for (int i = 0; i < n; ++i) {
    eta[i] = (i % 2 ? 0.01 : -0.01);
    phi[i] = 0.0;
  }
  const double dt = 0.01;
  w_now[20] = -0.6 * 9.81 * dt;  // a = -0.6 g at node 20 only
  const std::vector<double> before = eta;
  EXPECT_EQ(breaking_filter({0.7, 5}, 9.81, dt, dx, w_now, w_prev, u, eta, phi, scratch), 0);
  EXPECT_EQ(eta, before);
  EXPECT_EQ(breaking_filter({0.5, 5}, 9.81, dt, dx, w_now, w_prev, u, eta, phi, scratch), 1);
  for (int i = 0; i < n; ++i) {
    if (i >= 15 && i <= 25) {
      EXPECT_NEAR(eta[i], 0.0, 1e-15) << i;  // [1/4 1/2 1/4] removes the 2 dx wave
    } else {
      EXPECT_EQ(eta[i], before[i]) << i;
    }
  }
}

TEST(FnpfBreakingFilter, CarriesAStandingWaveThePotentialModelCannotAndStaysOffForGentleOnes) {
  // a = 0.12 m on 0.4 m (ka = 0.38): without the filter the crests sharpen until the Laplace
  // solve fails (measured: t = 8.7 s); with beta = 0.5 the model runs the 10 periods.
  EXPECT_THROW(steep_standing_wave(0.12, 0.0), std::runtime_error);
  const SteepRun filtered = steep_standing_wave(0.12, 0.5);
  EXPECT_GT(filtered.stats.breaking_filter_steps, 0);
  for (double e : filtered.eta) ASSERT_TRUE(std::isfinite(e));
  const SteepRun gentle = steep_standing_wave(0.03, 0.5);
  EXPECT_EQ(gentle.stats.breaking_filter_steps, 0);
}

TEST(FnpfRecordFile, HoldsEtaEverywhereAtEveryRecordedStepAndRefusesAnUnwritablePath) {
  const std::string file =
      (std::filesystem::temp_directory_path() / ("fnpf_record_" + std::to_string(::getpid()) + ".h5")).string();
  nlohmann::json spec = flume_spec();
  spec["record"] = {{"file", file}, {"every", 2}};
  std::vector<double> last;
  double t_last = 0.0;
  {
    auto source = make_source(spec, 0.4, 9.81);
    auto& fnpf = dynamic_cast<FnpfSource&>(*source);
    source->advance_to(2.4);
    EXPECT_EQ(source->describe()["record_rows"].get<long>(), fnpf.model().steps() / 2 + 1);
    if (fnpf.model().steps() % 2 == 0) {
      last.assign(fnpf.model().eta().begin(), fnpf.model().eta().end());
      t_last = fnpf.model().time();
    }
  }
  H5::H5File f(file, H5F_ACC_RDONLY);
  H5::DataSet eta = f.openDataSet("eta"), t = f.openDataSet("t");
  hsize_t dims[2];
  eta.getSpace().getSimpleExtentDims(dims);
  EXPECT_EQ(dims[1], 401u);
  std::vector<double> all(dims[0] * dims[1]), times(dims[0]);
  eta.read(all.data(), H5::PredType::NATIVE_DOUBLE);
  t.read(times.data(), H5::PredType::NATIVE_DOUBLE);
  EXPECT_EQ(times[0], 0.0);  // the initial state, then every second step
  EXPECT_NEAR(times[1], 2 * 0.024, 1e-12);
  if (!last.empty()) {
    EXPECT_NEAR(times.back(), t_last, 1e-12);
    for (std::size_t i = 0; i < 401; ++i) ASSERT_EQ(all[(dims[0] - 1) * 401 + i], last[i]);
  }
  std::filesystem::remove(file);
  spec["record"] = {{"file", "/no/such/dir/x.h5"}};
  try {
    make_source(spec, 0.4, 9.81);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("source.record.file: \"/no/such/dir/x.h5\": cannot create: no such file"));
  }
}

namespace {

FnpfSettings current_flume(double current, bool bump) {
  FnpfSettings s = basin(201, 9, 20.0, 0.4);
  s.grid.clustered = true;
  if (bump) {
    s.bathymetry.x = {7.0, 9.0, 11.0, 13.0};
    s.bathymetry.h = {0.4, 0.3, 0.3, 0.4};
  }
  s.dt = 0.04;
  s.current = current;
  s.zones = {{0.0, 4.0, false, true, RelaxationShape::polynomial, 3.5},
             {16.0, 20.0, false, false, RelaxationShape::polynomial, 3.5}};
  return s;
}

}  // namespace

TEST(FnpfCurrent, AUniformCurrentOverAFlatBedIsAnExactSteadyState) {
  FnpfModel m(current_flume(0.2, false), nullptr);
  for (int n = 0; n < 250; ++n) m.step();
  for (double e : m.eta()) ASSERT_LT(std::abs(e), 1e-12);
  std::vector<double> u, w;
  m.velocities(u, w);
  for (std::size_t p = 0; p < u.size(); ++p) {
    ASSERT_NEAR(u[p], 0.2, 1e-12);
    ASSERT_NEAR(w[p], 0.0, 1e-12);
  }
}

TEST(FnpfCurrent, SteadyFlowOverABumpFollowsBernoulliAndContinuity) {
  // q = 0.2 m/s x 0.4 m through flux walls, over a bump to 0.3 m: on its flat top u (0.3 + eta)
  // = q and u^2/2 + g eta = 0.2^2/2 give eta = -1.625 mm. The model's eta at x = 10 m, averaged
  // over 10-60 s (a long wave rings between the zones, +-0.7 mm): measured -1.584 mm.
  FnpfModel m(current_flume(0.2, true), nullptr);
  double sum = 0.0;
  int n = 0;
  while (m.time() < 60.0 - 1e-9) {
    m.step();
    if (m.time() > 10.0) {
      sum += m.eta()[100];
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, -1.625e-3, 0.05 * 1.625e-3);
}

TEST(FnpfCurrent, TheTargetMustCarryTheFlumesCurrent) {
  nlohmann::json s = flume_spec();
  s["current"] = 0.1;
  EXPECT_THAT(spec_error(s), HasSubstr("source.current: the flume's current"));  // target has 0
  s["target"]["current_value"] = 0.1;
  s["length"] = 8.0;  // small: only the spec is checked here
  s["absorption"] = {{"x_begin", 5.0}, {"x_end", 8.0}};
  EXPECT_EQ(spec_error(s), "no error");
  s["target"] = {{"kind", "airy"}, {"H", 0.05}, {"T", 1.2}};
  EXPECT_THAT(spec_error(s), HasSubstr("airy and irregular targets carry none"));
  s = flume_spec();
  s["current"] = 0.1;
  s["linear"] = true;
  EXPECT_THAT(spec_error(s), HasSubstr("source.current: needs the nonlinear model"));
}
