#include "sph_client/sph/rigid_body.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "common/input_error.hpp"

namespace wavebroker::sph {
namespace {

// T contribution r x f: a scalar in 2-D (r_x f_z - r_z f_x), the cross product in 3-D.
template <int D>
AngVec<D> moment_of(const Vec<D>& r, const Vec<D>& f) {
  if constexpr (D == 2) {
    return AngVec<2>(r[0] * f[1] - r[1] * f[0]);
  } else {
    return r.cross(f);
  }
}

// Omega x r: in 2-D Omega (-r_z, r_x).
template <int D>
Vec<D> spin_velocity(const AngVec<D>& w, const Vec<D>& r) {
  if constexpr (D == 2) {
    return w[0] * Vec<2>(-r[1], r[0]);
  } else {
    return w.cross(r);
  }
}

// The state turned by the rotation vector phi (world frame): theta += phi in 2-D; in 3-D
// R <- exp([phi]x) R by Rodrigues' formula.
template <int D>
void turn(BodyState<D>& s, const AngVec<D>& phi) {
  if constexpr (D == 2) {
    s.theta += phi[0];
    const double c = std::cos(s.theta), sn = std::sin(s.theta);
    s.rotation << c, -sn, sn, c;
  } else {
    const double angle = phi.norm();
    if (angle == 0.0) return;
    const Vec<3> k = phi / angle;
    Eigen::Matrix3d K;
    K << 0.0, -k[2], k[1], k[2], 0.0, -k[0], -k[1], k[0], 0.0;
    const Eigen::Matrix3d E =
        Eigen::Matrix3d::Identity() + std::sin(angle) * K + (1.0 - std::cos(angle)) * K * K;
    s.rotation = E * s.rotation;
  }
}

void require(bool ok, const std::string& where, const std::string& what) {
  if (!ok) throw InputError(where + ": " + what);
}

}  // namespace

template <int D>
void mass_properties_from_cells(const std::vector<Vec<D>>& positions, double dp, double mass,
                                Vec<D>& centre, AngMat<D>& inertia) {
  require(!positions.empty(), "body", "no particles");
  require(mass > 0.0 && std::isfinite(mass), "body.mass", "expected a positive number [kg]");
  require(dp > 0.0, "body", "dp must be positive");
  centre.setZero();
  for (const auto& x : positions) centre += x;
  centre /= static_cast<double>(positions.size());
  const double m = mass / static_cast<double>(positions.size());
  inertia.setZero();
  for (const auto& x : positions) {
    const Vec<D> r = x - centre;
    if constexpr (D == 2) {
      inertia(0, 0) += m * r.squaredNorm();
    } else {
      inertia += m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
    }
  }
  // Each cell's own inertia about its centre: m (dp^2 + dp^2) / 12 about every axis.
  inertia += AngMat<D>::Identity() * (mass * dp * dp / 6.0);
}

template <int D>
std::size_t RigidBodies<D>::add(const BodySpec<D>& spec, Particles<D>& P,
                                const std::vector<std::size_t>& members) {
  const std::string where = "body " + spec.name;
  const bool driven = static_cast<bool>(spec.driven);
  require(driven || (spec.mass > 0.0 && std::isfinite(spec.mass)), where + ".mass",
          "expected a positive number [kg]");
  require(driven || (spec.inertia.allFinite() && spec.inertia.isApprox(spec.inertia.transpose()) &&
                     Eigen::LLT<AngMat<D>>(spec.inertia).info() == Eigen::Success),
          where + ".inertia", "expected a symmetric positive definite inertia [kg m^2]");
  require(spec.centre.allFinite() && spec.velocity.allFinite() && spec.omega.allFinite(), where,
          "centre, velocity and omega must be finite");
  require(spec.damping.allFinite() && (spec.damping.array() >= 0.0).all() &&
              spec.angular_damping.allFinite() && (spec.angular_damping.array() >= 0.0).all(),
          where + ".damping", "expected finite dampers >= 0");
  require(!members.empty(), where, "has no particles");
  require(members_.size() + members.size() < std::numeric_limits<std::uint32_t>::max(), where,
          "too many body particles");
  const auto b = static_cast<std::uint32_t>(specs_.size());
  std::vector<std::size_t> sorted = members;  // all checked before anything changes
  std::sort(sorted.begin(), sorted.end());
  require(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end(), where,
          "a particle is listed twice");
  for (std::size_t i : members) {
    require(i < P.size(), where, "particle index out of range");
    require(P.kind[i] != ParticleKind::body, where, "particle already belongs to a body");
  }
  for (std::size_t i : members) {
    P.kind[i] = ParticleKind::body;
    P.tag[i] = static_cast<std::uint32_t>(members_.size());
    members_.push_back(Member{b, P.pos[i] - spec.centre, P.ghost[i]});
  }
  specs_.push_back(spec);
  BodyState<D> s;
  s.centre = spec.centre;
  s.velocity = spec.velocity;
  s.omega = spec.omega;
  if (driven) {
    Vec<D> d, v;
    spec.driven(time_, d, v);
    require(d.allFinite() && v.allFinite(), where, "its prescribed motion is not finite at the start");
    s.centre = spec.centre + d;
    s.velocity = v;
    s.omega.setZero();
  }
  states_.push_back(s);
  saved_.push_back(s);
  velocity_prev_.push_back(s.velocity);
  omega_prev_.push_back(s.omega);
  counts_.push_back(members.size());
  place(P);
  return b;
}

template <int D>
void RigidBodies<D>::sum_forces(const Particles<D>& P, const Rates<D>& r) {
  for (auto& s : states_) {
    s.force.setZero();
    s.moment.setZero();
  }
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != ParticleKind::body) continue;
    BodyState<D>& s = states_[members_[P.tag[i]].body];
    const Vec<D> f = P.mass[i] * r.acc[i];
    s.force += f;
    s.moment += moment_of<D>(P.pos[i] - s.centre, f);
  }
}

template <int D>
Vec<D> RigidBodies<D>::acceleration(std::size_t b) const {
  const Vec<D> damper = -specs_[b].damping.cwiseProduct(states_[b].velocity);
  Vec<D> a = (states_[b].force + damper) / specs_[b].mass + gravity_;
  for (int d = 0; d < D; ++d) {
    if (specs_[b].fixed[d]) a[d] = 0.0;
  }
  return a;
}

template <int D>
AngVec<D> RigidBodies<D>::angular_acceleration(std::size_t b) const {
  const BodyState<D>& s = states_[b];
  const AngVec<D> moment = s.moment - specs_[b].angular_damping.cwiseProduct(s.omega);
  AngVec<D> alpha;
  if constexpr (D == 2) {
    alpha = moment / specs_[b].inertia(0, 0);
  } else {
    const Eigen::Matrix3d I = s.rotation * specs_[b].inertia * s.rotation.transpose();
    alpha = I.ldlt().solve(moment - s.omega.cross(I * s.omega));
  }
  for (int k = 0; k < alpha.size(); ++k) {
    if (specs_[b].fixed[D + k]) alpha[k] = 0.0;
  }
  return alpha;
}

template <int D>
void RigidBodies<D>::update(Particles<D>& P, const Rates<D>& r, MotionStage stage, double dt) {
  if (empty()) return;
  sum_forces(P, r);
  const double half = 0.5 * dt;
  const double t_stage = time_ + (stage == MotionStage::symplectic_predictor ? half : dt);
  for (std::size_t b = 0; b < size(); ++b) {
    if (specs_[b].driven) {
      BodyState<D>& s = states_[b];
      Vec<D> d, v;
      specs_[b].driven(t_stage, d, v);
      s.centre = specs_[b].centre + d;
      s.velocity = v;
      continue;
    }
    const Vec<D> A = acceleration(b);
    const AngVec<D> alpha = angular_acceleration(b);
    BodyState<D>& s = states_[b];
    switch (stage) {
      case MotionStage::symplectic_predictor:
        saved_[b] = s;
        s.centre += half * s.velocity;
        turn<D>(s, half * s.omega);
        s.velocity += half * A;
        s.omega += half * alpha;
        break;
      case MotionStage::symplectic_corrector: {
        const BodyState<D>& n = saved_[b];
        const Vec<D> v1 = n.velocity + dt * A;
        const AngVec<D> w1 = n.omega + dt * alpha;
        const Vec<D> force = s.force;
        const AngVec<D> moment = s.moment;
        s = n;
        s.centre += half * (n.velocity + v1);
        turn<D>(s, half * (n.omega + w1));
        s.velocity = v1;
        s.omega = w1;
        s.force = force;
        s.moment = moment;
        break;
      }
      case MotionStage::verlet_leapfrog:
      case MotionStage::verlet_euler: {
        const bool euler = stage == MotionStage::verlet_euler;
        const Vec<D> v_n = s.velocity;
        const AngVec<D> w_n = s.omega;
        s.centre += dt * v_n + (half * dt) * A;
        turn<D>(s, dt * w_n + (half * dt) * alpha);
        s.velocity = euler ? Vec<D>(v_n + dt * A) : Vec<D>(velocity_prev_[b] + (2.0 * dt) * A);
        s.omega = euler ? AngVec<D>(w_n + dt * alpha) : AngVec<D>(omega_prev_[b] + (2.0 * dt) * alpha);
        velocity_prev_[b] = v_n;
        omega_prev_[b] = w_n;
        break;
      }
    }
  }
  if (stage != MotionStage::symplectic_predictor) time_ += dt;
  place(P);
}

template <int D>
void RigidBodies<D>::place(Particles<D>& P) const {
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != ParticleKind::body) continue;
    const Member& m = members_[P.tag[i]];
    const BodyState<D>& s = states_[m.body];
    const Vec<D> r = s.rotation * m.offset;
    P.pos[i] = s.centre + r;
    P.vel[i] = s.velocity + spin_velocity<D>(s.omega, r);
    P.ghost[i] = s.rotation * m.ghost;
  }
}

template void mass_properties_from_cells<2>(const std::vector<Vec<2>>&, double, double, Vec<2>&,
                                            AngMat<2>&);
template void mass_properties_from_cells<3>(const std::vector<Vec<3>>&, double, double, Vec<3>&,
                                            AngMat<3>&);
template class RigidBodies<2>;
template class RigidBodies<3>;

}  // namespace wavebroker::sph
