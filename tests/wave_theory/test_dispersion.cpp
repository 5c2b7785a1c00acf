// Linear dispersion solver: inverse-function test over kd = 1e-3 ... 1e2, and both limits.

#include <cmath>

#include <gtest/gtest.h>

#include "wave_theory/dispersion.hpp"

namespace wavebroker::waves {
namespace {

constexpr double g = 9.81;

TEST(Dispersion, RecoversTheWavenumberFromItsFrequencyOverSixDecadesOfKd) {
  const double d = 0.4;
  for (double kd = 1e-3; kd <= 1e2 * 1.0001; kd *= std::pow(10.0, 0.25)) {
    const double k = kd / d;
    const double omega = std::sqrt(g * k * std::tanh(kd));
    const double k_solved = solve_dispersion(omega, d, g);
    EXPECT_NEAR(k_solved / k, 1.0, 1e-12) << "kd = " << kd;
  }
}

TEST(Dispersion, ShallowAndDeepLimits) {
  // Shallow: with s = omega^2 d / g -> 0, tanh y = y - y^3/3 + ... gives
  // kd = sqrt(s) (1 + s/6 + O(s^2)); the leading term is the long-wave k = omega / sqrt(g d).
  // Deep: k -> omega^2 / g (Dean & Dalrymple 1991, table 3.2).
  const double omega = 2.0 * M_PI / 10.0;
  const double shallow_d = 0.01;
  const double s = omega * omega * shallow_d / g;  // 4.0e-4
  const double kd = solve_dispersion(omega, shallow_d, g) * shallow_d;
  EXPECT_NEAR(kd / std::sqrt(s), 1.0, 1e-4);                 // long-wave limit, O(s) off
  EXPECT_NEAR(kd / (std::sqrt(s) * (1 + s / 6)), 1.0, 1e-7);  // O(s^2) = 1.6e-7 * O(1)
  const double omega_deep = 2.0 * M_PI / 1.0;
  EXPECT_NEAR(solve_dispersion(omega_deep, 100.0, g) / (omega_deep * omega_deep / g), 1.0, 1e-14);
}

TEST(Dispersion, PaperCaseWavelength) {
  // d = 0.4 m, T = 1.2 s (paper section 5): linear wavelength 1.9362 m (kd = 1.2980), the value
  // of omega^2 = g k tanh(kd) checked to round-off below.
  const double omega = 2.0 * M_PI / 1.2;
  const double k = solve_dispersion(omega, 0.4, g);
  EXPECT_NEAR(omega * omega, g * k * std::tanh(k * 0.4), 1e-12);
  EXPECT_NEAR(2.0 * M_PI / k, 1.9362, 1e-4);
}

TEST(Dispersion, RejectsNonPhysicalInput) {
  EXPECT_THROW(solve_dispersion(0.0, 1.0, g), std::invalid_argument);
  EXPECT_THROW(solve_dispersion(1.0, -1.0, g), std::invalid_argument);
  EXPECT_THROW(solve_dispersion(NAN, 1.0, g), std::invalid_argument);
}

}  // namespace
}  // namespace wavebroker::waves
