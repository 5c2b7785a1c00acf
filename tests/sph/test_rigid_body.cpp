// Rigid bodies (sph_client/sph/rigid_body.hpp) without SPH: mass properties of a body of whole
// cells against the analytic rectangle and cuboid, and the motion update through the real time
// integrators (integrators.hpp) with rates functors that stand in for the fluid: a constant
// force (the parabola, exact), a linear spring and a torsional spring (harmonic, observed second
// order in dt for both schemes), fixed degrees of freedom, and a 3-D spin (Rodrigues, exact).

#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "sph_client/sph/integrators.hpp"
#include "sph_client/sph/rigid_body.hpp"

namespace wavebroker::sph {
namespace {

// A body of nx x nz whole cells of side dp with its lower left corner at `lower`, as wall
// particles in P (mass rho0 dp^2 each, rho0 = 1000).
std::vector<std::size_t> add_block(Particles<2>& P, Vec<2> lower, int nx, int nz, double dp) {
  std::vector<std::size_t> idx;
  for (int i = 0; i < nx; ++i) {
    for (int k = 0; k < nz; ++k) {
      idx.push_back(P.size());
      P.add(lower + dp * Vec<2>(i + 0.5, k + 0.5), Vec<2>::Zero(), 1000.0, 1000.0 * dp * dp,
            ParticleKind::wall);
    }
  }
  return idx;
}

BodySpec<2> block_spec(const Particles<2>& P, const std::vector<std::size_t>& idx, double dp,
                       double mass) {
  BodySpec<2> s;
  std::vector<Vec<2>> x;
  for (auto i : idx) x.push_back(P.pos[i]);
  s.mass = mass;
  mass_properties_from_cells<2>(x, dp, mass, s.centre, s.inertia);
  return s;
}

TEST(RigidBody, MassPropertiesOfWholeCellsAreTheRectanglesAndTheCuboids) {
  Particles<2> P;
  const double dp = 0.01;
  const auto idx = add_block(P, Vec<2>(1.85, 0.3), 30, 20, dp);  // the Ren box, 0.3 m x 0.2 m
  const BodySpec<2> s = block_spec(P, idx, dp, 30.0);
  EXPECT_NEAR(s.centre[0], 2.0, 1e-12);
  EXPECT_NEAR(s.centre[1], 0.4, 1e-12);
  EXPECT_NEAR(s.inertia(0, 0), 30.0 * (0.09 + 0.04) / 12.0, 1e-12);  // 0.325 kg m^2/m

  std::vector<Vec<3>> x;
  const double a = 0.2, b = 0.1, c = 0.4;  // 4 x 2 x 8 cells of 0.05 m
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 8; ++k) x.emplace_back(0.05 * (i + 0.5), 0.05 * (j + 0.5), 0.05 * (k + 0.5));
  Vec<3> centre;
  AngMat<3> I;
  mass_properties_from_cells<3>(x, 0.05, 6.0, centre, I);
  EXPECT_NEAR((centre - Vec<3>(a / 2, b / 2, c / 2)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(I(0, 0), 6.0 * (b * b + c * c) / 12.0, 1e-12);
  EXPECT_NEAR(I(1, 1), 6.0 * (a * a + c * c) / 12.0, 1e-12);
  EXPECT_NEAR(I(2, 2), 6.0 * (a * a + b * b) / 12.0, 1e-12);
  EXPECT_NEAR(I(0, 1), 0.0, 1e-12);

  Vec<2> c2;
  AngMat<2> I2;
  EXPECT_THROW(mass_properties_from_cells<2>({}, dp, 1.0, c2, I2), InputError);
  EXPECT_THROW(mass_properties_from_cells<2>({Vec<2>::Zero()}, dp, 0.0, c2, I2), InputError);
}

TEST(RigidBody, BadSpecsAreRefused) {
  Particles<2> P;
  const auto idx = add_block(P, Vec<2>::Zero(), 3, 2, 0.1);
  BodySpec<2> s = block_spec(P, idx, 0.1, 1.0);
  RigidBodies<2> bodies;
  BodySpec<2> bad = s;
  bad.mass = 0.0;
  EXPECT_THROW(bodies.add(bad, P, idx), InputError);
  bad = s;
  bad.inertia(0, 0) = -1.0;
  EXPECT_THROW(bodies.add(bad, P, idx), InputError);
  EXPECT_THROW(bodies.add(s, P, {0, 99}), InputError);
  EXPECT_THROW(bodies.add(s, P, {0, 1, 1}), InputError);
  EXPECT_EQ(P.kind[0], ParticleKind::wall) << "a refused body changes nothing";
  bodies.add(s, P, idx);
  EXPECT_EQ(P.kind[idx[0]], ParticleKind::body);
  EXPECT_THROW(bodies.add(s, P, idx), InputError);  // already in a body
}

// Runs a body of 3 x 2 cells for t_end with fixed dt under the per-particle accelerations
// acc(P, bodies) (the stand-in for the fluid), with the chosen scheme; returns the bodies.
// Steps P with the bodies moved by the integrator's motion hook: Verlet (Euler every
// euler_every steps, 0: only the first) or Symplectic.
void step_bodies(Particles<2>& P, RigidBodies<2>& bodies, const RatesFunction<2>& rates, bool verlet,
                 int euler_every, double dt, long steps) {
  MotionHook<2> hook = [&](Particles<2>& s, const Rates<2>& r, MotionStage st, double h) {
    bodies.update(s, r, st, h);
  };
  if (verlet) {
    VerletIntegrator<2> integ(rates, euler_every);
    integ.set_motion_hook(hook);
    for (long n = 0; n < steps; ++n) integ.step(P, dt);
  } else {
    SymplecticIntegrator<2> integ(rates);
    integ.set_motion_hook(hook);
    for (long n = 0; n < steps; ++n) integ.step(P, dt);
  }
}

template <class Acc>
RigidBodies<2> run(const BodySpec<2>& spec_in, bool verlet, double dt, double t_end, Acc acc,
                   Particles<2>* out = nullptr) {
  Particles<2> P;
  const double dp = 0.1;
  const auto idx = add_block(P, Vec<2>(-0.15, -0.1), 3, 2, dp);
  BodySpec<2> spec = block_spec(P, idx, dp, spec_in.mass);
  spec.velocity = spec_in.velocity;
  spec.omega = spec_in.omega;
  spec.fixed = spec_in.fixed;
  spec.damping = spec_in.damping;
  spec.angular_damping = spec_in.angular_damping;
  RigidBodies<2> bodies;
  bodies.add(spec, P, idx);
  bodies.set_gravity(Vec<2>(0.0, -9.81));
  RatesFunction<2> rates = [&](const Particles<2>& s, Rates<2>& r) {
    for (std::size_t i = 0; i < s.size(); ++i) r.acc[i] = acc(s, bodies, i);
  };
  step_bodies(P, bodies, rates, verlet, 0, dt, std::lround(t_end / dt));
  if (out) *out = P;
  return bodies;
}

TEST(RigidBody, ConstantForceGivesTheParabolaExactlyWithBothSchemes) {
  // Every particle pushed with 2 m/s^2 along x (6 particles of 10 kg: F = 120 N/m) on a body of
  // 30 kg/m: A = (4, -9.81) m/s^2 with gravity.
  BodySpec<2> spec;
  spec.mass = 30.0;
  spec.velocity = Vec<2>(0.5, 1.0);
  const auto push = [](const Particles<2>&, const RigidBodies<2>&, std::size_t) {
    return Vec<2>(2.0, 0.0);
  };
  for (bool verlet : {false, true}) {
    const RigidBodies<2> b = run(spec, verlet, 1e-3, 0.5, push);
    const double t = 0.5;
    const BodyState<2>& s = b.state(0);
    EXPECT_NEAR(s.centre[0], 0.5 * t + 0.5 * 4.0 * t * t, 1e-12) << verlet;
    EXPECT_NEAR(s.centre[1], 0.1 - 0.1 + 1.0 * t - 0.5 * 9.81 * t * t, 1e-12) << verlet;
    EXPECT_NEAR(s.velocity[0], 0.5 + 4.0 * t, 1e-12) << verlet;
    EXPECT_NEAR(s.force[0], 120.0, 1e-9) << verlet;
    EXPECT_NEAR(s.theta, 0.0, 1e-15) << verlet;
  }
}

TEST(RigidBody, SpringsAreSecondOrderInTimeAndFixedDofsStayPut) {
  // Linear spring on x (k = 40 N/m per m, M = 10 kg/m: omega = 2 rad/s) and a torsional spring
  // (kappa = I omega_r^2 with omega_r = 3 rad/s), gravity held by fixing z. The per-particle
  // accelerations give F = -k x and T = -kappa theta on the symmetric body.
  BodySpec<2> spec;
  spec.mass = 10.0;
  spec.velocity = Vec<2>(0.2, 0.0);  // x(t) = 0.1 sin(2 t)
  spec.omega(0) = 0.3;               // theta(t) = 0.1 sin(3 t)
  spec.fixed = {false, true, false};
  const double k = 40.0, w_r = 3.0;
  const auto springs = [&](const Particles<2>& P, const RigidBodies<2>& B, std::size_t i) -> Vec<2> {
    const BodyState<2>& s = B.state(0);
    const double m_total = 6.0 * P.mass[i];
    const Vec<2> r = P.pos[i] - s.centre;
    double r2_sum = 0.0;  // sum of m |r|^2 over the 6 particles
    for (std::size_t j = 0; j < P.size(); ++j) r2_sum += P.mass[j] * (P.pos[j] - s.centre).squaredNorm();
    const double kappa = B.spec(0).inertia(0, 0) * w_r * w_r;
    return Vec<2>(-k * s.centre[0] / m_total, 10.0) + (-kappa * s.theta / r2_sum) * Vec<2>(-r[1], r[0]);
  };
  const double t_end = 1.0;
  for (bool verlet : {false, true}) {
    double err_x[2], err_t[2];
    for (int level = 0; level < 2; ++level) {
      const double dt = level == 0 ? 4e-3 : 2e-3;
      Particles<2> P;
      const RigidBodies<2> b = run(spec, verlet, dt, t_end, springs, &P);
      err_x[level] = std::abs(b.state(0).centre[0] - 0.1 * std::sin(2.0 * t_end));
      err_t[level] = std::abs(b.state(0).theta - 0.1 * std::sin(3.0 * t_end));
      EXPECT_NEAR(b.state(0).centre[1], 0.0, 1e-15) << "z is fixed";
      // the particles follow the body rigidly
      const Vec<2> r = P.pos[0] - b.state(0).centre;
      EXPECT_NEAR(std::atan2(r[1], r[0]) - std::atan2(-0.05, -0.1), b.state(0).theta, 1e-12);
    }
    const double order_x = std::log2(err_x[0] / err_x[1]);
    const double order_t = std::log2(err_t[0] / err_t[1]);
    std::printf("%s: x error %.3g -> %.3g (order %.3f), theta error %.3g -> %.3g (order %.3f)\n",
                verlet ? "Verlet" : "Symplectic", err_x[0], err_x[1], order_x, err_t[0], err_t[1],
                order_t);
    // Measured: Symplectic 2.000 / 2.000, Verlet 2.018 / 1.995 (errors 1e-7 to 2e-6 at dt = 2e-3).
    EXPECT_NEAR(order_x, 2.0, 0.1) << verlet << " err " << err_x[0] << " " << err_x[1];
    EXPECT_NEAR(order_t, 2.0, 0.1) << verlet << " err " << err_t[0] << " " << err_t[1];
    EXPECT_LT(err_x[1], 1e-5);
    EXPECT_LT(err_t[1], 1e-5);
  }
}

TEST(RigidBody, LinearDamperDecaysTheVelocityExponentiallyAtSecondOrder) {
  // Gravity balanced by a constant push (6 particles of 10 kg/m at 9.81 m/s^2 on M = 60 kg/m),
  // dampers c = 30 N s/m per m on x and z and 3 N m s on theta: V(t) = V0 exp(-c t / M),
  // Omega(t) = Omega0 exp(-c_t t / I). Observed order in dt: 2.00 in both schemes.
  BodySpec<2> spec;
  spec.mass = 60.0;
  spec.velocity = Vec<2>(0.5, 0.2);
  spec.omega(0) = 1.0;
  spec.damping = Vec<2>(30.0, 30.0);
  spec.angular_damping(0) = 3.0;
  const auto lift = [](const Particles<2>&, const RigidBodies<2>&, std::size_t) { return Vec<2>(0.0, 9.81); };
  for (bool verlet : {false, true}) {
    double err[2];
    for (int k = 0; k < 2; ++k) {
      const double dt = 2e-3 / (1 << k), t = 1.0;
      const RigidBodies<2> b = run(spec, verlet, dt, t, lift);
      const double decay = std::exp(-30.0 / 60.0 * t);
      const double I = b.spec(0).inertia(0, 0);
      err[k] = std::abs(b.state(0).velocity[0] - 0.5 * decay) + std::abs(b.state(0).velocity[1] - 0.2 * decay) +
               std::abs(b.state(0).omega[0] - std::exp(-3.0 / I * t));
      EXPECT_NEAR(b.state(0).centre[0], 0.5 * 60.0 / 30.0 * (1.0 - decay), 1e-4) << verlet;
    }
    const double order = std::log2(err[0] / err[1]);
    EXPECT_NEAR(order, 2.0, 0.1) << verlet << ": errors " << err[0] << ", " << err[1];  // 2.005, 2.000
  }
}

TEST(RigidBody, DrivenBodyIsAtItsPrescribedPlaceAtEveryStageOfBothSchemes) {
  // A paddle-like prescribed translation s(t) = (A sin(w t), 0): the body ignores the force on it
  // (still summed), its particles sit at X0 + s(t) with velocity s'(t) at the time of each stage:
  // the Symplectic corrector's rates (t^n + dt/2) see it at s(t^n + dt/2).
  const double A = 0.04, w = 2.0 * 3.14159265358979323846 / 1.2, dt = 1e-3;
  for (bool verlet : {false, true}) {
    Particles<2> P;
    const auto idx = add_block(P, Vec<2>(-0.15, -0.1), 3, 2, 0.1);
    BodySpec<2> spec;
    spec.centre = Vec<2>(0.0, 0.0);
    spec.driven = [&](double t, Vec<2>& d, Vec<2>& v) {
      d = Vec<2>(A * std::sin(w * t), 0.0);
      v = Vec<2>(A * w * std::cos(w * t), 0.0);
    };
    RigidBodies<2> bodies;
    bodies.add(spec, P, idx);
    bodies.set_gravity(Vec<2>(0.0, -9.81));
    long evaluations = 0;
    double worst_stage = 0.0;
    RatesFunction<2> rates = [&](const Particles<2>& s, Rates<2>& r) {
      // Symplectic: evaluation 2n at t^n, 2n+1 at t^n + dt/2; Verlet: evaluation n at t^n.
      const double t = verlet ? evaluations * dt : (evaluations / 2) * dt + (evaluations % 2) * 0.5 * dt;
      worst_stage = std::max(worst_stage, std::abs(s.pos[idx[0]][0] - (-0.1 + A * std::sin(w * t))));
      ++evaluations;
      for (std::size_t i = 0; i < s.size(); ++i) r.acc[i] = Vec<2>(5.0, 0.0);
    };
    const long steps = 500;
    step_bodies(P, bodies, rates, verlet, 40, dt, steps);
    const double t = steps * dt;
    EXPECT_LT(worst_stage, 1e-12) << verlet;
    const BodyState<2>& st = bodies.state(0);
    EXPECT_NEAR(st.centre[0], A * std::sin(w * t), 1e-12) << verlet;
    EXPECT_NEAR(st.centre[1], 0.0, 1e-15) << verlet;
    EXPECT_NEAR(st.velocity[0], A * w * std::cos(w * t), 1e-12) << verlet;
    EXPECT_NEAR(P.vel[idx[3]][0], A * w * std::cos(w * t), 1e-12) << verlet;
    EXPECT_NEAR(st.force[0], 6 * 10.0 * 5.0, 1e-9) << verlet;  // 6 particles of 10 kg/m
  }
}

TEST(RigidBody, ThreeDimensionalSpinAboutAPrincipalAxisIsExact) {
  // No force, no gravity: a cuboid spinning at 2 rad/s about z stays spinning, R(t) = Rz(2 t).
  Particles<3> P;
  std::vector<std::size_t> idx;
  std::vector<Vec<3>> x;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 3; ++k) {
        idx.push_back(P.size());
        x.emplace_back(0.1 * (i - 1.5), 0.1 * (j - 0.5), 0.1 * (k - 1.0));
        P.add(x.back(), Vec<3>::Zero(), 1000.0, 1.0, ParticleKind::wall);
      }
  BodySpec<3> spec;
  spec.mass = 24.0;
  mass_properties_from_cells<3>(x, 0.1, spec.mass, spec.centre, spec.inertia);
  spec.omega = Vec<3>(0.0, 0.0, 2.0);
  RigidBodies<3> bodies;
  bodies.add(spec, P, idx);
  RatesFunction<3> zero = [](const Particles<3>&, Rates<3>&) {};
  SymplecticIntegrator<3> integ(zero);
  integ.set_motion_hook([&](Particles<3>& s, const Rates<3>& r, MotionStage st, double h) {
    bodies.update(s, r, st, h);
  });
  for (int n = 0; n < 500; ++n) integ.step(P, 1e-3);
  const double a = 2.0 * 0.5;
  Eigen::Matrix3d Rz;
  Rz << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  EXPECT_LT((bodies.state(0).rotation - Rz).norm(), 1e-12);
  EXPECT_LT((bodies.state(0).omega - spec.omega).norm(), 1e-12);
  EXPECT_LT((P.pos[0] - Rz * x[0]).norm(), 1e-12);
  EXPECT_LT((P.vel[0] - spec.omega.cross(P.pos[0])).norm(), 1e-12);
}

}  // namespace
}  // namespace wavebroker::sph
