#pragma once
// Rigid floating bodies made of boundary particles (paper section 5; DualSPHysics' floating
// bodies, shared/notes/dualsphysics.md section 3, after Canelas et al. 2015).
//
// A body is a set of ParticleKind::body particles. They take part in the interaction like the
// walls' dynamic boundary particles (DBC; with the wall correction, mDBC through their ghost
// nodes, which turn with the body), and compute_rates also gives each of them the acceleration
// the fluid's pressure and viscosity impose on it, a_i (interaction.hpp; gravity not included).
// The fluid's force and moment on the body are the sums of the reactions:
//
//   F = sum_i m_i a_i,      T = sum_i (x_i - X) x m_i a_i                      [N/m, N m/m in 2-D]
//
// with m_i the particles' own (fluid) mass, rho0 dp^D; the momentum the fluid loses to the body
// pair by pair (eq. 5 is antisymmetric). Then Newton and Euler for the body (mass M, inertia I
// about the centre of mass X, both its own, not the particles'):
//
//   dV/dt = F / M + g,     I dOmega/dt = T - Omega x (I Omega)   (I = R I0 R^T in 3-D; the last
//                                                                 term vanishes in 2-D)
//
// plus optional linear dampers (BodySpec::damping: F_i -= c_i V_i, T_k -= c_k Omega_k), taken at
// the stage's velocity like the fluid force (explicit).
//   dX/dt = V,             dR/dt = [Omega]x R                     (2-D: d theta/dt = Omega)
//
// and the particles move rigidly: x_i = X + R r_i, v_i = V + Omega x (x_i - X), ghost_i = R g_i,
// with r_i and g_i their offset and ghost offset in the body frame at the start.
//
// 2-D: the x-z plane (Vec<2> = (x, z)); the pitch theta is positive anticlockwise (from +x
// towards +z), Omega a scalar, T = r_x F_z - r_z F_x. (The case runner's body.csv reports pitch,
// its rate and the moment about +y, the opposite sign, as the measured data: floating_bodies.hpp.) 3-D: Omega and T are vectors, R a rotation
// matrix updated by the exponential map (Rodrigues) over each step.
//
// Time scheme, the same as the fluid's (integrators.hpp), through MotionStage:
//
//   symplectic_predictor (rates at n):     V^{n+1/2} = V^n + dt/2 A^n,  X^{n+1/2} = X^n + dt/2 V^n
//   symplectic_corrector (rates at n+1/2): V^{n+1} = V^n + dt A^{n+1/2},
//                                          X^{n+1} = X^n + dt (V^n + V^{n+1}) / 2
//   verlet (rates at n):                   X^{n+1} = X^n + dt V^n + dt^2/2 A^n,
//                                          V^{n+1} = V^{n-1} + 2 dt A^n (V^n + dt A^n on Euler
//                                          steps)
//
// and likewise Omega and the rotation (theta^{n+1} = theta^n + dt (Omega^n + Omega^{n+1}) / 2,
// and the exponential map of that mean rotation in 3-D). DualSPHysics moves its floating bodies
// by the old velocity only (explicit Euler inside each stage, note section 3); the form here is
// the fluid's own, second order (tests/sph/test_rigid_body.cpp: a body under a constant force
// follows the parabola exactly, a spring-mass body is second order).
//
// Constraints. Each degree of freedom can be fixed (2-D: x, z, theta; 3-D: x, y, z, rx, ry, rz,
// world axes): its acceleration is zero, so it keeps its initial velocity (zero by default). A
// body with every DOF fixed is a fixed structure whose force is still measured.
//
// Driven bodies (BodySpec::driven: a wavemaker paddle, wave_theory/piston_wavemaker.hpp): the motion
// is prescribed, a translation X(t) = X0 + s(t), V = s'(t), no rotation, evaluated at the stage's
// own time (predictor t^n + dt/2, corrector and Verlet t^n + dt; the bodies count their time from
// 0 with the solver's steps). The fluid's force on them is still summed (the paddle force).
//
// No added mass: the coupling is partitioned and explicit, as in DualSPHysics, so very light
// bodies (M much below the added mass) are its known weak point.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sph_client/sph/integrators.hpp"
#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/vec.hpp"

namespace wavebroker::sph {

/// Angular quantities: a scalar in 2-D (about the axis normal to the x-z plane), a vector in 3-D.
template <int D>
using AngVec = Eigen::Matrix<double, D == 2 ? 1 : 3, 1>;
template <int D>
using AngMat = Eigen::Matrix<double, D == 2 ? 1 : 3, D == 2 ? 1 : 3>;
template <int D>
using Rotation = Eigen::Matrix<double, D, D>;

/// Degrees of freedom: 2-D x, z, theta; 3-D x, y, z, rx, ry, rz.
template <int D>
inline constexpr int kBodyDofs = D == 2 ? 3 : 6;

/// What a body is, given at set-up.
template <int D>
struct BodySpec {
  std::string name = "body";
  double mass = 0.0;                   ///< M [kg] (per metre of span in 2-D), > 0
  Vec<D> centre = Vec<D>::Zero();      ///< centre of mass at the start [m]
  AngMat<D> inertia = AngMat<D>::Zero();  ///< about the centre, body frame [kg m^2] (per m in 2-D)
  Vec<D> velocity = Vec<D>::Zero();    ///< initial V [m/s]
  AngVec<D> omega = AngVec<D>::Zero(); ///< initial Omega [rad/s]
  std::array<bool, kBodyDofs<D>> fixed{};  ///< fixed DOFs (see the header)
  /// Linear dampers on the body (a power take-off, or a mooring's damping): F = -damping_i V_i
  /// per world axis [N s/m, per m of span in 2-D] and T = -angular_damping_k Omega_k [N m s];
  /// the power taken out is sum damping_i V_i^2 + angular_damping_k Omega_k^2. Zero: none.
  Vec<D> damping = Vec<D>::Zero();
  AngVec<D> angular_damping = AngVec<D>::Zero();
  /// Prescribed translation (see the header): driven(t, s, ds_dt) gives s(t) [m] and s'(t) [m/s].
  /// Set: mass, inertia, fixed and the initial velocities are not used.
  std::function<void(double t, Vec<D>& s, Vec<D>& ds_dt)> driven;
};

/// The motion of one body.
template <int D>
struct BodyState {
  Vec<D> centre = Vec<D>::Zero();      ///< X [m]
  Rotation<D> rotation = Rotation<D>::Identity();  ///< R, body frame to world
  double theta = 0.0;                  ///< 2-D: the pitch, accumulated [rad] (0 in 3-D)
  Vec<D> velocity = Vec<D>::Zero();    ///< V [m/s]
  AngVec<D> omega = AngVec<D>::Zero(); ///< Omega [rad/s]
  Vec<D> force = Vec<D>::Zero();       ///< F of the last rate evaluation, fluid only [N/m in 2-D]
  AngVec<D> moment = AngVec<D>::Zero();  ///< T about X of the last evaluation [N m/m in 2-D]
};

/// Mass properties a body made of whole lattice cells has (DualSPHysics computes them from its
/// particles the same way): every particle the centre of a cell of side dp carrying M / N.
///   centre  X = mean of the positions
///   inertia I = sum_i (M/N) (|r_i|^2 delta - r_i r_i^T) + the cells' own, M dp^2 / 6 (2-D) or
///               M dp^2 / 6 on the diagonal (3-D)
/// so a rectangle of whole cells gets M (a^2 + b^2) / 12 exactly. Throws InputError when there
/// are no positions or M <= 0.
template <int D>
void mass_properties_from_cells(const std::vector<Vec<D>>& positions, double dp, double mass,
                                Vec<D>& centre, AngMat<D>& inertia);

template <int D>
class RigidBodies {
 public:
  RigidBodies() = default;

  /// Adds a body made of the particles of P with indices `members` (they become
  /// ParticleKind::body and get their tag). Returns the body's index. Throws InputError when the
  /// spec is out of range (mass, inertia not positive definite, a member out of range or already
  /// in a body).
  std::size_t add(const BodySpec<D>& spec, Particles<D>& P, const std::vector<std::size_t>& members);

  std::size_t size() const { return specs_.size(); }
  bool empty() const { return specs_.empty(); }
  const BodySpec<D>& spec(std::size_t b) const { return specs_[b]; }
  const BodyState<D>& state(std::size_t b) const { return states_[b]; }
  std::size_t particle_count(std::size_t b) const { return counts_[b]; }

  /// Gravity the bodies feel [m/s^2] (the interaction's).
  void set_gravity(const Vec<D>& g) { gravity_ = g; }

  /// Sums the fluid's force and moment on every body from the rates (see the header), stores
  /// them in the states and returns nothing. Called by update(); exposed for tests.
  void sum_forces(const Particles<D>& P, const Rates<D>& r);

  /// The motion update of one stage (the header's table) from the rates of that stage, then the
  /// body particles placed rigidly (position, velocity, ghost offset). The hook the integrators
  /// call after their own update of the particles.
  void update(Particles<D>& P, const Rates<D>& r, MotionStage stage, double dt);

  /// Places every body particle from the states (used after add() too).
  void place(Particles<D>& P) const;

 private:
  struct Member {
    std::uint32_t body;
    Vec<D> offset;  // r_i, body frame [m]
    Vec<D> ghost;   // g_i, body frame [m]
  };
  Vec<D> acceleration(std::size_t b) const;
  AngVec<D> angular_acceleration(std::size_t b) const;

  std::vector<BodySpec<D>> specs_;
  std::vector<BodyState<D>> states_;
  std::vector<BodyState<D>> saved_;  // state n (Symplectic), for the corrector
  std::vector<Vec<D>> velocity_prev_;       // V^{n-1} (Verlet)
  std::vector<AngVec<D>> omega_prev_;       // Omega^{n-1} (Verlet)
  std::vector<std::size_t> counts_;
  std::vector<Member> members_;  // indexed by Particles::tag
  Vec<D> gravity_ = Vec<D>::Zero();
  double time_ = 0.0;  // t^n of the step in progress [s] (driven bodies)
};

extern template class RigidBodies<2>;
extern template class RigidBodies<3>;

}  // namespace wavebroker::sph
