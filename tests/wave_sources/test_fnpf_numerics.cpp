// The FNPF model's building blocks: finite-difference weights, mirrored stencils, GMRES, the
// block-tridiagonal preconditioner, relaxation weights, Savitzky-Golay weights.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "wave_sources/fnpf/block_tridiagonal.hpp"
#include "wave_sources/fnpf/fd_stencil.hpp"
#include "wave_sources/fnpf/gmres.hpp"
#include "wave_sources/fnpf/relaxation_zone.hpp"
#include "wave_sources/fnpf/savitzky_golay.hpp"

using namespace wavebroker::waves::fnpf;

TEST(FdWeights, ReproduceTheClassicCentredAndOneSidedFormulas) {
  const std::vector<double> x = {-3, -2, -1, 0, 1, 2, 3};
  const auto d1 = fd_weights(0.0, x, 1);  // 6th order: (-1, 9, -45, 0, 45, -9, 1) / 60
  const double ref1[] = {-1, 9, -45, 0, 45, -9, 1};
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(d1[j], ref1[j] / 60.0, 1e-14);
  const auto d2 = fd_weights(0.0, x, 2);  // (2, -27, 270, -490, 270, -27, 2) / 180
  const double ref2[] = {2, -27, 270, -490, 270, -27, 2};
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(d2[j], ref2[j] / 180.0, 1e-13);
  const std::vector<double> y = {0, 1, 2};
  const auto one_sided = fd_weights(0.0, y, 1);  // (-3, 4, -1) / 2
  EXPECT_NEAR(one_sided[0], -1.5, 1e-14);
  EXPECT_NEAR(one_sided[1], 2.0, 1e-14);
  EXPECT_NEAR(one_sided[2], -0.5, 1e-14);
}

TEST(FdWeights, ObservedOrderOnClusteredNodesIsTheStencilWidthMinusOne) {
  // d/dx sin(x) at x0 on a non-uniform 7-node stencil shrunk by 2: error ratio 2^6 (scales large
  // enough that the truncation error, not round-off, is measured).
  auto error = [](double scale) {
    std::vector<double> x;
    for (int j = 0; j < 7; ++j) x.push_back(0.3 + scale * std::sin(0.2 * j + 0.1 * j * j));
    const auto w = fd_weights(0.3 + scale * 0.5, x, 1);
    double d = 0.0;
    for (int j = 0; j < 7; ++j) d += w[j] * std::sin(x[j]);
    return std::abs(d - std::cos(0.3 + scale * 0.5));
  };
  const double order = std::log2(error(0.8) / error(0.4));
  EXPECT_NEAR(order, 6.0, 0.5);  // 7 nodes, first derivative at an arbitrary point: order 6
  EXPECT_GT(error(0.4), 1e-11);  // still truncation, far above round-off
}

TEST(MirroredStencils, OddDerivativesVanishAtWallsAndEvenFunctionsKeepTheCentredAccuracy) {
  const int n = 21;
  std::vector<double> x(n), f(n);
  for (int i = 0; i < n; ++i) {
    x[i] = 0.1 * i;
    f[i] = std::cos(std::numbers::pi * x[i] / 2.0);  // even about x = 0 and x = 2
  }
  const Stencils d1 = make_mirrored_stencils(x, 7, 1), d2 = make_mirrored_stencils(x, 7, 2);
  EXPECT_NEAR(d1.apply(0, f.data()), 0.0, 1e-14);
  EXPECT_NEAR(d1.apply(n - 1, f.data()), 0.0, 1e-14);
  const double k = std::numbers::pi / 2.0;
  for (int i : {0, 1, 2, 10, 19, 20}) {
    EXPECT_NEAR(d1.apply(i, f.data()), -k * std::sin(k * x[i]), 2e-7) << i;
    EXPECT_NEAR(d2.apply(i, f.data()), -k * k * std::cos(k * x[i]), 2e-6) << i;
  }
}

TEST(Gmres, SolvesANonSymmetricSystemToTheToleranceItReports) {
  const int n = 200;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> a(n * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) a[i * n + j] = (i == j ? 4.0 : 0.0) + 0.5 * u(rng) / std::sqrt(n);
  }
  const LinearMap apply = [&](const double* in, double* out) {
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int j = 0; j < n; ++j) s += a[i * n + j] * in[j];
      out[i] = s;
    }
  };
  const LinearMap jacobi = [&](const double* in, double* out) {
    for (int i = 0; i < n; ++i) out[i] = in[i] / a[i * n + i];
  };
  std::vector<double> b(n), x(n, 0.0), r(n);
  for (double& v : b) v = u(rng);
  Gmres g(n, 5);  // small restart: the restarts are exercised
  const GmresResult res = g.solve(apply, jacobi, b.data(), x.data(), 1e-10, 500);
  ASSERT_TRUE(res.converged);
  apply(x.data(), r.data());
  double rn = 0.0, bn = 0.0;
  for (int i = 0; i < n; ++i) {
    rn += (b[i] - r[i]) * (b[i] - r[i]);
    bn += b[i] * b[i];
  }
  EXPECT_LE(std::sqrt(rn / bn), 1e-10);
  EXPECT_NEAR(std::sqrt(rn / bn), res.residual, 1e-12);
  EXPECT_GT(res.iterations, 5);
}

TEST(BlockTridiagonal, MatchesTheMatrixItFactorises) {
  const int columns = 30, m = 5, n = columns * m;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    const int c = i / m;
    for (int j = std::max(0, (c - 1) * m); j < std::min(n, (c + 2) * m); ++j) {
      t.emplace_back(i, j, i == j ? 8.0 : u(rng));
    }
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  const BlockTridiagonalLU lu(a, m);
  Eigen::VectorXd b = Eigen::VectorXd::Random(n), x(n);
  lu.solve(b.data(), x.data());
  EXPECT_LE((a * x - b).norm() / b.norm(), 1e-13);
  t.emplace_back(0, n - 1, 1.0);  // a far coupling is refused
  a.setFromTriplets(t.begin(), t.end());
  EXPECT_THROW(BlockTridiagonalLU(a, m), std::invalid_argument);
}

TEST(Relaxation, WeightsRunFromTheComputedSolutionToTheTarget) {
  for (auto shape : {RelaxationShape::polynomial, RelaxationShape::exponential}) {
    EXPECT_DOUBLE_EQ(relaxation_weight(shape, 3.5, 0.0), 1.0);
    EXPECT_NEAR(relaxation_weight(shape, 3.5, 1.0), 0.0, 1e-15);
    double last = 1.0;
    for (double xh = 0.05; xh <= 1.0; xh += 0.05) {
      const double g = relaxation_weight(shape, 3.5, xh);
      EXPECT_LT(g, last);
      last = g;
    }
  }
  EXPECT_NEAR(relaxation_weight(RelaxationShape::polynomial, 3.5, 0.5), 1.0 - std::pow(0.5, 3.5), 1e-15);
  // A zone at the left end: G = 0 at x = 0 (the target), 1 at its inner edge x = 4.
  std::vector<double> x;
  for (int i = 0; i <= 100; ++i) x.push_back(0.1 * i);
  const RelaxationZone z({0.0, 4.0, true, true, RelaxationShape::polynomial, 3.5}, x);
  ASSERT_EQ(z.size(), 41);
  EXPECT_NEAR(z.target_weight.front(), 1.0, 1e-15);
  EXPECT_NEAR(z.target_weight.back(), 0.0, 1e-15);
  std::vector<double> field(x.size(), 1.0), target(z.size(), 3.0);
  z.blend(field, target);
  EXPECT_DOUBLE_EQ(field[0], 3.0);
  EXPECT_DOUBLE_EQ(field[40], 1.0);
  EXPECT_DOUBLE_EQ(field[41], 1.0);
}

TEST(SavitzkyGolay, KeepsPolynomialsOfItsDegreeAndDampsTheGridScale) {
  const auto w = savitzky_golay_weights(13, 10);
  double sum = 0.0;
  for (double v : w) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  std::vector<double> f(40), scratch;
  for (int i = 0; i < 40; ++i) f[i] = std::pow(0.05 * i, 9) - 2.0 * 0.05 * i;
  std::vector<double> g = f;
  savitzky_golay_smooth(g, w, scratch);
  for (int i = 0; i < 40; ++i) EXPECT_NEAR(g[i], f[i], 1e-10 * (1.0 + std::abs(f[i])));
  std::vector<double> zigzag(40);
  for (int i = 0; i < 40; ++i) zigzag[i] = (i % 2 ? 1.0 : -1.0);
  savitzky_golay_smooth(zigzag, w, scratch);
  EXPECT_LT(std::abs(zigzag[20]), 0.45);  // the 2 dx wave keeps 0.40 of its height per pass
}
