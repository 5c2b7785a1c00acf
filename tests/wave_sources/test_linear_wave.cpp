// Airy wave: the fields satisfy the linear boundary-value problem they come from (continuity,
// bed condition, linearised kinematic surface condition) and travel at the phase speed.

#include <cmath>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "wave_sources/cross_fade.hpp"
#include "wave_sources/linear_wave.hpp"
#include "wave_sources/source_factory.hpp"

namespace wavebroker::waves {
namespace {

using ::testing::HasSubstr;

LinearWaveParams paper_wave() {
  LinearWaveParams p;
  p.H = 0.1;
  p.T = 1.2;
  p.depth = 0.4;
  return p;
}

TEST(LinearWave, CrestAtOriginAndAmplitude) {
  LinearWave w(paper_wave());
  EXPECT_DOUBLE_EQ(w.eta(0.0, 0.0), 0.05);
  EXPECT_NEAR(w.eta(0.25 * w.wavelength(), 0.0), 0.0, 1e-15);
}

TEST(LinearWave, TravelsAtThePhaseSpeed) {
  LinearWave w(paper_wave());
  const double c = w.wavelength() / 1.2;
  for (double tau : {0.1, 0.37, 2.5}) {
    EXPECT_NEAR(w.eta(0.3 + c * tau, 0.2 + tau), w.eta(0.3, 0.2), 1e-14);
  }
  LinearWaveParams back = paper_wave();
  back.direction = -1;
  LinearWave wb(back);
  EXPECT_NEAR(wb.eta(0.3 - c * 0.4, 0.2 + 0.4), wb.eta(0.3, 0.2), 1e-14);
  EXPECT_LT(wb.u(0.0, 0.0, 0.0), 0.0);  // crest moving towards -x carries u < 0
}

TEST(LinearWave, SatisfiesContinuityAndTheBedCondition) {
  LinearWave w(paper_wave());
  const double h = 1e-5;
  const double scale = 0.05 * 2 * M_PI / 1.2 * w.wavenumber();  // a omega k
  for (double z : {-0.39, -0.2, -0.05, 0.0}) {
    for (double x : {0.1, 0.7}) {
      const double t = 0.3;
      const double dudx = (w.u(x + h, z, t) - w.u(x - h, z, t)) / (2 * h);
      const double dwdz = (w.w(x, z + h, t) - w.w(x, z - h, t)) / (2 * h);
      EXPECT_NEAR((dudx + dwdz) / scale, 0.0, 1e-6) << "x=" << x << " z=" << z;
    }
  }
  EXPECT_NEAR(w.w(0.3, -0.4, 0.7), 0.0, 1e-15);
}

TEST(LinearWave, SatisfiesTheLinearisedKinematicSurfaceCondition) {
  // d eta / dt = w at z = 0 (Dean & Dalrymple 1991, eq. 3.19), checked under the crests where
  // z = 0 lies in the water.
  LinearWave w(paper_wave());
  const double h = 1e-6, t = 0.5;
  int checked = 0;
  for (double x = 0.0; x < w.wavelength(); x += 0.05) {
    if (w.eta(x, t) < 0.0) continue;
    const double detadt = (w.eta(x, t + h) - w.eta(x, t - h)) / (2 * h);
    EXPECT_NEAR(detadt, w.w(x, 0.0, t), 1e-7) << "x = " << x;
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(LinearWave, RampStartsFromRestAndReachesFullHeight) {
  LinearWaveParams p = paper_wave();
  p.ramp_periods = 2;
  LinearWave w(p);
  EXPECT_EQ(w.eta(0.0, 0.0), 0.0);
  EXPECT_EQ(w.u(0.0, -0.2, 0.0), 0.0);
  EXPECT_TRUE(w.ramping(1.0));
  EXPECT_FALSE(w.ramping(2.4));
  EXPECT_DOUBLE_EQ(w.eta(0.0, 2.4 + 1.2 * 3), 0.05);
}

TEST(LinearWave, QueriesOutsideTheWaterColumnThrow) {
  LinearWave w(paper_wave());
  EXPECT_THROW(w.u(0.0, 0.06, 0.0), std::domain_error);   // crest is at 0.05
  EXPECT_THROW(w.w(0.0, -0.41, 0.0), std::domain_error);  // bed at -0.4
  EXPECT_NO_THROW(w.u(0.0, 0.05, 0.0));
}

TEST(SourceFactory, BuildsAiryFromItsSpec) {
  auto s = make_source({{"kind", "airy"}, {"H", 0.1}, {"T", 1.2}}, 0.4, 9.81);
  EXPECT_EQ(s->describe()["kind"], "airy");
  EXPECT_NEAR(s->describe()["wavelength"].get<double>(), 1.9362, 1e-4);
}

TEST(SourceFactory, ErrorsNameTheKey) {
  auto message = [](const nlohmann::json& spec) {
    try {
      make_source(spec, 0.4, 9.81);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message({{"kind", "airy"}, {"H", 0.1}, {"T", 1.2}, {"period", 2}}),
              HasSubstr("source.period: unknown key"));
  EXPECT_THAT(message({{"kind", "airy"}, {"H", -0.1}, {"T", 1.2}}), HasSubstr("source.H"));
  EXPECT_THAT(message({{"kind", "airy"}, {"H", 0.35}, {"T", 1.2}}), HasSubstr("0.78"));
  EXPECT_THAT(message({{"kind", "airy"}, {"H", 0.1}}), HasSubstr("source.T: missing"));
  EXPECT_THAT(message({{"kind", "airy"}, {"H", 0.1}, {"T", 1.2}, {"depth", 0.5}}),
              HasSubstr("source.depth"));
  EXPECT_THAT(message({{"kind", "airy"}, {"H", 0.1}, {"T", 1e300}}), HasSubstr("kd"));
  EXPECT_THAT(message({{"kind", "fnpf"}}), HasSubstr("source.length: missing"));
  EXPECT_THAT(message({{"kind", "tsunami"}}), HasSubstr("unknown wave-source kind"));
}

TEST(CrossFade, StartsAtTheOldSourceEndsAtTheNewAndNeverJumps) {
  LinearWaveParams a = paper_wave();
  LinearWaveParams b = paper_wave();
  b.H = 0.06;
  b.T = 1.5;
  b.phase = 2.0;
  const double t0 = 3.0, fade = 2.0;
  CrossFade f(std::make_unique<LinearWave>(a), std::make_unique<LinearWave>(b), t0, fade);
  LinearWave ra(a), rb(b);
  EXPECT_DOUBLE_EQ(f.eta(0.2, t0), ra.eta(0.2, t0));
  EXPECT_DOUBLE_EQ(f.eta(0.2, t0 + fade), rb.eta(0.2, t0 + fade));
  EXPECT_DOUBLE_EQ(f.u(0.2, -0.2, t0 + fade + 1), rb.u(0.2, -0.2, t0 + fade + 1));
  // |d eta/dt| of the blend is bounded by max|d eta_i/dt| + max|eta_b - eta_a| * |ds/dt|:
  // a_a omega_a + a_b omega_b ... taken as the sum, plus (a_a + a_b) pi / (2 T_f).
  const double bound = 0.05 * 2 * M_PI / 1.2 + 0.03 * 2 * M_PI / 1.5 + 0.08 * M_PI / (2 * fade);
  const double dt = 1e-3;
  double worst = 0.0;
  for (double t = t0 - 0.5; t < t0 + fade + 0.5; t += dt) {
    worst = std::max(worst, std::abs(f.eta(0.2, t + dt) - f.eta(0.2, t)) / dt);
  }
  EXPECT_LE(worst, bound);
  // The blended profile equals the level-by-level blend, clamping included.
  std::vector<double> z;
  for (double zi = -0.395; zi < 0.1; zi += 0.01) z.push_back(zi);
  for (double t : {t0 + 0.3, t0 + 1.1}) {
    std::vector<double> fast(z.size()), ref(z.size());
    EXPECT_EQ(f.u_profile(0.2, z, t, fast), f.WaveSource::u_profile(0.2, z, t, ref));
    for (std::size_t i = 0; i < z.size(); ++i) EXPECT_NEAR(fast[i], ref[i], 1e-15) << i;
  }
  EXPECT_TRUE(f.finished(t0 + fade + 1e-9));
  EXPECT_FALSE(f.finished(t0 + 0.5 * fade));
}

}  // namespace
}  // namespace wavebroker::waves

namespace wavebroker::waves {
namespace {

TEST(LinearWave, ProfileMatchesPointwiseVelocitiesAndClampsAboveTheSurface) {
  LinearWave w(paper_wave());
  std::vector<double> z;
  for (double zi = -0.395; zi < 0.2; zi += 0.01) z.push_back(zi);
  for (double t : {0.0, 0.31, 0.77}) {
    std::vector<double> fast(z.size()), reference(z.size());
    const auto above_fast = w.u_profile(0.3, z, t, fast);
    const auto above_ref = w.WaveSource::u_profile(0.3, z, t, reference);  // generic loop over u()
    EXPECT_EQ(above_fast, above_ref);
    EXPECT_GT(above_fast, 0u);
    for (std::size_t i = 0; i < z.size(); ++i) EXPECT_NEAR(fast[i], reference[i], 1e-15) << i;
    EXPECT_DOUBLE_EQ(fast.back(), w.u(0.3, w.eta(0.3, t), t));
  }
}

}  // namespace
}  // namespace wavebroker::waves
