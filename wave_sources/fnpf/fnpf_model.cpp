#include "wave_sources/fnpf/fnpf_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "common/format.hpp"
#include "wave_sources/fnpf/savitzky_golay.hpp"

namespace wavebroker::waves::fnpf {
namespace {

using Vec = Eigen::VectorXd;

void factorise(Eigen::SparseLU<Eigen::SparseMatrix<double>>& lu,
               const Eigen::SparseMatrix<double>& a, const char* what) {
  lu.analyzePattern(a);
  lu.factorize(a);
  if (lu.info() != Eigen::Success) {
    throw std::runtime_error(std::string("fnpf: the ") + what +
                             " cannot be factorised (singular: check the grid and the bathymetry)");
  }
}

}  // namespace

FnpfModel::FnpfModel(FnpfSettings settings, const WaveSource* target)
    : s_(std::move(settings)), target_(target), grid_(make_sigma_grid(s_.grid, s_.bathymetry)) {
  const int nx = grid_.nx(), n = grid_.size();
  if (!(s_.dt > 0.0) || s_.solver.restart < 1 || s_.solver.max_iterations < 1 ||
      s_.smoothing.every < 1 || !(s_.g > 0.0)) {
    throw std::invalid_argument("fnpf: dt, g, restart, max_iterations and smoothing.every must be positive");
  }
  for (const RelaxationZoneSpec& z : s_.zones) {
    zones_.emplace_back(z, grid_.x);
    if (z.generation && target_ == nullptr) {
      throw std::invalid_argument("fnpf: a generation zone needs a target source");
    }
  }
  eta_.assign(nx, 0.0);
  phi_s_.assign(nx, 0.0);
  phi_.assign(n, 0.0);
  b_.assign(n, 0.0);
  eta_x_.assign(nx, 0.0);
  eta_xx_.assign(nx, 0.0);
  for (auto& k : k_eta_) k.assign(nx, 0.0);
  for (auto& k : k_phi_) k.assign(nx, 0.0);
  y_eta_.assign(nx, 0.0);
  y_phi_.assign(nx, 0.0);
  // The linearised operator: the linear model's exact one, the nonlinear model's preconditioner.
  const std::vector<double> zero(nx, 0.0);
  coef_ = laplace_coefficients(grid_, zero, zero, zero);
  if (s_.linear) {
    factorise(precond_, assemble_laplace(grid_, grid_.high, coef_), "linear Laplace operator");
  } else if (s_.solver.method == LaplaceMethod::gmres) {
    const int w = s_.solver.preconditioner_width;
    if (w == 3 && s_.solver.block_lu) {  // couples neighbouring columns only: block Thomas
      block_pc_ = std::make_unique<BlockTridiagonalLU>(assemble_laplace(grid_, grid_.low, coef_),
                                                       grid_.nz());
    } else {
      factorise(precond_, assemble_laplace(grid_, make_derivatives(grid_.x, grid_.sigma, w), coef_),
                "preconditioner");
    }
    gmres_ = std::make_unique<Gmres>(n, s_.solver.restart);
  }
  if (s_.smoothing.points > 0) {
    sg_weights_ = savitzky_golay_weights(s_.smoothing.points, s_.smoothing.order);
  }
  if (s_.current != 0.0) {
    if (s_.linear) throw std::invalid_argument("fnpf: a current needs the nonlinear model");
    // The base flow Phi(x), Phi_x = q / h, q = U h(x0) (the same flux through every section and
    // through both end walls); the model's unknowns are phi' = phi - Phi, whose equations get
    // -(c_xx Phi_xx + c_x Phi_x) on the right (sigma-derivatives of Phi vanish).
    const double q = s_.current * grid_.h[0];
    current_u_.resize(nx);
    current_b_.assign(n, 0.0);
    for (int i = 0; i < nx; ++i) {
      current_u_[i] = q / grid_.h[i];
      const double phi_xx = -q * grid_.hx[i] / (grid_.h[i] * grid_.h[i]);
      for (int k = 0; k < grid_.nz(); ++k) {
        const int p = grid_.node(i, k);
        current_b_[p] = -(coef_.c_xx[p] * phi_xx + coef_.c_x[p] * current_u_[i]);
      }
    }
  }
}

void FnpfModel::set_state(std::span<const double> eta, std::span<const double> phi_surface,
                          double t) {
  if (eta.size() != eta_.size() || phi_surface.size() != phi_s_.size()) {
    throw std::invalid_argument("fnpf: set_state needs one value per column");
  }
  std::copy(eta.begin(), eta.end(), eta_.begin());
  std::copy(phi_surface.begin(), phi_surface.end(), phi_s_.begin());
  t_ = t;
  t_start_ = t;
  steps_at_start_ = steps_;
  phi_current_ = false;
  have_previous_ = false;
  have_w_previous_ = false;
}

void FnpfModel::solve_laplace(std::span<const double> eta, std::span<const double> phi_s) {
  const int nx = grid_.nx(), n = grid_.size();
  laplace_rhs(grid_, phi_s, b_.data());
  for (std::size_t p = 0; p < current_b_.size(); ++p) b_[p] += current_b_[p];
  ++stats_.solves;
  if (s_.linear) {
    Eigen::Map<Vec>(phi_.data(), n) = precond_.solve(Eigen::Map<const Vec>(b_.data(), n));
    return;
  }
  for (int i = 0; i < nx; ++i) {
    eta_x_[i] = grid_.high.dx.apply(i, eta.data());
    eta_xx_[i] = grid_.high.dxx.apply(i, eta.data());
  }
  for (int i = 0; i < nx; ++i) {
    if (!(eta[i] + grid_.h[i] > 0.0) || !std::isfinite(eta[i])) {
      throw std::runtime_error("fnpf: the free surface reached the bed or is not finite at x = " +
                               number_text(grid_.x[i]) + " m, t = " + number_text(t_) +
                               " s (the wave broke or the model went unstable)");
    }
  }
  coef_ = laplace_coefficients(grid_, eta, eta_x_, eta_xx_);
  if (s_.solver.method == LaplaceMethod::direct) {
    const Eigen::SparseMatrix<double> a = assemble_laplace(grid_, grid_.high, coef_);
    if (!direct_analysed_) {
      direct_.analyzePattern(a);
      direct_analysed_ = true;
    }
    direct_.factorize(a);
    if (direct_.info() != Eigen::Success) {
      throw std::runtime_error("fnpf: the Laplace operator is singular at t = " + number_text(t_));
    }
    Eigen::Map<Vec>(phi_.data(), n) = direct_.solve(Eigen::Map<const Vec>(b_.data(), n));
    return;
  }
  const LinearMap a = [this](const double* in, double* out) {
    apply_laplace(grid_, grid_.high, coef_, in, out, scratch_);
  };
  const LinearMap m_inv = [this, n](const double* in, double* out) {
    if (block_pc_) {
      block_pc_->solve(in, out);
    } else {
      Eigen::Map<Vec>(out, n) = precond_.solve(Eigen::Map<const Vec>(in, n));
    }
  };
  const GmresResult r =
      gmres_->solve(a, m_inv, b_.data(), phi_.data(), s_.solver.tolerance, s_.solver.max_iterations);
  stats_.iterations += r.iterations;
  stats_.max_iterations = std::max(stats_.max_iterations, r.iterations);
  stats_.max_residual = std::max(stats_.max_residual, r.residual);
  if (!r.converged) {
    throw std::runtime_error("fnpf: GMRES did not reach the tolerance " +
                             number_text(s_.solver.tolerance) + " in " +
                             std::to_string(r.iterations) + " iterations at t = " +
                             number_text(t_) + " s (residual " + number_text(r.residual) + ")");
  }
}

void FnpfModel::rates(std::span<const double> eta, std::span<const double> phi_s,
                      std::span<double> deta, std::span<double> dphi) {
  const int nx = grid_.nx(), nz = grid_.nz();
  const double g = s_.g;
  for (int i = 0; i < nx; ++i) {
    const double w = grid_.high.ds.apply(nz - 1, phi_.data() + static_cast<std::ptrdiff_t>(i) * nz) /
                     coef_.depth[i];
    if (s_.linear) {
      deta[i] = w;
      dphi[i] = -g * eta[i];
      continue;
    }
    const double ex = eta_x_[i];
    const double base = current_u_.empty() ? 0.0 : current_u_[i];  // Phi_x of a current
    const double px = base + grid_.high.dx.apply(i, phi_s.data());
    const double q = 1.0 + ex * ex;
    deta[i] = -ex * px + w * q;                                  // (Z1)
    // (Z2), less the constant U^2 / 2 of the current at x0 (a Bernoulli constant is arbitrary;
    // this one keeps still water with a current still)
    dphi[i] = -g * eta[i] - 0.5 * (px * px - s_.current * s_.current - w * w * q);
  }
}

void FnpfModel::surface_velocities(std::span<const double> phi_s) {
  // After the first stage's solve: w at the surface and u_s = phi_s,x - w eta_x.
  const int nx = grid_.nx(), nz = grid_.nz();
  w_surface_.resize(nx);
  u_surface_.resize(nx);
  for (int i = 0; i < nx; ++i) {
    w_surface_[i] = grid_.high.ds.apply(nz - 1, phi_.data() + static_cast<std::ptrdiff_t>(i) * nz) /
                    coef_.depth[i];
    const double base = current_u_.empty() ? 0.0 : current_u_[i];
    u_surface_[i] = base + grid_.high.dx.apply(i, phi_s.data()) - w_surface_[i] * eta_x_[i];
  }
}

void FnpfModel::step() {
  const int nx = grid_.nx(), n = grid_.size();
  const double dt = s_.dt;
  // First guesses of the stage solves, extrapolated linearly in time from the solutions before
  // (stage times t, t + dt/2, t + dt/2, t + dt): they save GMRES iterations, not accuracy.
  auto extrapolate = [&](const std::vector<double>& from, const std::vector<double>& older,
                         double factor) {
    for (int p = 0; p < n; ++p) phi_[p] = from[p] + factor * (from[p] - older[p]);
  };
  if (!phi_current_) solve_laplace(eta_, phi_s_);  // from the last stage's solution
  phi_stage1_ = phi_;
  rates(eta_, phi_s_, k_eta_[0], k_phi_[0]);
  if (s_.breaking.beta > 0.0) surface_velocities(phi_s_);
  const double c[3] = {0.5 * dt, 0.5 * dt, dt};
  for (int stage = 1; stage < 4; ++stage) {
    for (int i = 0; i < nx; ++i) {
      y_eta_[i] = eta_[i] + c[stage - 1] * k_eta_[stage - 1][i];
      y_phi_[i] = phi_s_[i] + c[stage - 1] * k_phi_[stage - 1][i];
    }
    if (s_.relax_every_stage) relax(y_eta_, y_phi_, t_ + c[stage - 1]);
    if (stage == 1 && have_previous_) extrapolate(phi_stage1_, phi_previous_, 0.5);
    if (stage == 3) extrapolate(phi_, phi_stage1_, 1.0);  // phi_ holds stage 3 (t + dt/2)
    solve_laplace(y_eta_, y_phi_);
    rates(y_eta_, y_phi_, k_eta_[stage], k_phi_[stage]);
  }
  phi_previous_.swap(phi_stage1_);
  have_previous_ = true;
  for (int i = 0; i < nx; ++i) {
    eta_[i] += dt / 6.0 * (k_eta_[0][i] + 2.0 * k_eta_[1][i] + 2.0 * k_eta_[2][i] + k_eta_[3][i]);
    phi_s_[i] += dt / 6.0 * (k_phi_[0][i] + 2.0 * k_phi_[1][i] + 2.0 * k_phi_[2][i] + k_phi_[3][i]);
  }
  ++steps_;
  t_ = t_start_ + static_cast<double>(steps_ - steps_at_start_) * dt;  // no round-off drift
  relax(eta_, phi_s_, t_);
  if (s_.breaking.beta > 0.0) {
    if (have_w_previous_) {
      const int flagged = breaking_filter(s_.breaking, s_.g, dt, grid_.high.dx, w_surface_,
                                          w_surface_previous_, u_surface_, eta_, phi_s_, sg_scratch_);
      if (flagged > 0) {
        ++stats_.breaking_filter_steps;
        stats_.breaking_filter_nodes += flagged;
      }
    }
    w_surface_previous_.swap(w_surface_);
    have_w_previous_ = true;
  }
  if (!sg_weights_.empty() && steps_ % s_.smoothing.every == 0) {
    savitzky_golay_smooth(eta_, sg_weights_, sg_scratch_);
    savitzky_golay_smooth(phi_s_, sg_weights_, sg_scratch_);
    ++stats_.smoothing_passes;
  }
  phi_current_ = false;  // phi_ keeps the last stage's solution: the next solve's first guess
}

void FnpfModel::target_surface(const RelaxationZone& z, double t, std::vector<double>& eta_t,
                               std::vector<double>& phi_t) const {
  // eta of the target at the nodes, and its surface potential from d phi_s/dx = u + w eta_x at
  // the surface, integrated node to node with the cubic through four neighbours (4th order):
  //   int_{x_j}^{x_j+1} f = dx (-f_j-1 + 13 f_j + 13 f_j+1 - f_j+2) / 24,
  // one-sided (9, 19, -5, 1)/24 at the zone's ends. Its level: zero mean under a Hann window over
  // the zone, which is (to its small side lobes) the zero spatial mean of a wave's own potential
  // when the zone spans two or more wavelengths, so that the pinned level does not oscillate.
  const int n = z.size();
  const double r = s_.ramp(t);
  eta_t.resize(n);
  phi_t.assign(n, 0.0);
  std::vector<double> f(n);
  constexpr double kDelta = 1e-6;  // [m] central difference for eta_x
  for (int j = 0; j < n; ++j) {
    const double x = grid_.x[z.first + j];
    const double e = target_->eta(x, t);
    const double ex = (target_->eta(x + kDelta, t) - target_->eta(x - kDelta, t)) / (2.0 * kDelta);
    eta_t[j] = r * e;
    // phi_s' = phi_s - Phi: the target's surface slope less the current's base flow; the ramp
    // scales the wave only (the current runs from t = 0)
    const double base = current_u_.empty() ? 0.0 : current_u_[z.first + j];
    f[j] = r * (target_->u(x, e, t) + target_->w(x, e, t) * ex - base);
  }
  const double dx = grid_.dx;
  for (int j = 0; j + 1 < n; ++j) {
    double inc;
    if (n < 4) {
      inc = 0.5 * (f[j] + f[j + 1]);
    } else if (j == 0) {
      inc = (9.0 * f[0] + 19.0 * f[1] - 5.0 * f[2] + f[3]) / 24.0;
    } else if (j == n - 2) {
      inc = (9.0 * f[j + 1] + 19.0 * f[j] - 5.0 * f[j - 1] + f[j - 2]) / 24.0;
    } else {
      inc = (-f[j - 1] + 13.0 * f[j] + 13.0 * f[j + 1] - f[j + 2]) / 24.0;
    }
    phi_t[j + 1] = phi_t[j] + dx * inc;
  }
  double num = 0.0, den = 0.0;
  for (int j = 0; j < n; ++j) {
    const double hann = n > 1 ? 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * j / (n - 1)) : 1.0;
    num += hann * phi_t[j];
    den += hann;
  }
  for (double& p : phi_t) p -= num / den;
}

void FnpfModel::relax(std::span<double> eta, std::span<double> phi_s, double t) {
  std::vector<double>& eta_t = relax_eta_;
  std::vector<double>& phi_t = relax_phi_;
  for (const RelaxationZone& z : zones_) {
    if (z.size() == 0) continue;
    if (z.spec.generation) {
      target_surface(z, t, eta_t, phi_t);
    } else {
      eta_t.assign(z.size(), 0.0);
      phi_t.assign(z.size(), 0.0);
    }
    z.blend(eta, eta_t);
    z.blend(phi_s, phi_t);
  }
}

void FnpfModel::velocities(std::vector<double>& u, std::vector<double>& w) {
  if (!phi_current_) {
    solve_laplace(eta_, phi_s_);
    phi_current_ = true;
  }
  const int nx = grid_.nx(), nz = grid_.nz();
  u.resize(grid_.size());
  w.resize(grid_.size());
  for (int i = 0; i < nx; ++i) {
    const double* col = phi_.data() + static_cast<std::ptrdiff_t>(i) * nz;
    for (int k = 0; k < nz; ++k) {
      const int p = grid_.node(i, k);
      const double ps = grid_.high.ds.apply(k, col);
      u[p] = (current_u_.empty() ? 0.0 : current_u_[i]) + grid_.high.dx.apply(i, phi_.data() + k, nz) +
             coef_.sigma_x[p] * ps;
      w[p] = ps / coef_.depth[i];
    }
  }
}

double FnpfModel::blend_surface(const SurfaceBlend& b, std::span<const double> x_ext,
                                std::span<const double> eta_ext) {
  // eta is overwritten, phi_s is not: the external (SPH) side supplies no potential, and one
  // rebuilt from its surface velocities would carry particle noise into phi_s,x and from there
  // into the velocity everywhere below. (Z2) makes phi_s follow the new eta within a step.
  if (x_ext.size() != eta_ext.size() || x_ext.size() < 2 || !(b.x_end > b.x_begin) ||
      !(b.width > 0.0) || 2.0 * b.width > b.x_end - b.x_begin + 1e-12 ||
      !(b.strength > 0.0 && b.strength <= 1.0) ||
      x_ext.front() > b.x_begin + 1e-12 || x_ext.back() < b.x_end - 1e-12) {
    throw std::invalid_argument(
        "fnpf: blend_surface needs samples covering [x_begin, x_end], 0 < 2 B <= x_end - x_begin "
        "and 0 < strength <= 1");
  }
  double largest = 0.0;
  for (int i = 0; i < grid_.nx(); ++i) {
    const double x = grid_.x[i];
    if (x < b.x_begin || x > b.x_end) continue;
    const bool masked = b.mask_end > b.mask_begin;
    if (masked && x >= b.mask_begin && x <= b.mask_end) continue;
    double edge = std::min(x - b.x_begin, b.x_end - x);
    // The mask's edges get the same ramp: a step in eta there breaks the model's x-derivatives.
    if (masked) edge = std::min(edge, x < b.mask_begin ? b.mask_begin - x : x - b.mask_end);
    const double f = edge >= b.width ? 1.0 : std::pow(edge / b.width, 3.5);  // eq. (18)
    const auto j = std::clamp<std::ptrdiff_t>(
        std::upper_bound(x_ext.begin(), x_ext.end(), x) - x_ext.begin(), 1,
        static_cast<std::ptrdiff_t>(x_ext.size()) - 1);
    const double a = (x - x_ext[j - 1]) / (x_ext[j] - x_ext[j - 1]);
    const double ext = eta_ext[j - 1] + a * (eta_ext[j] - eta_ext[j - 1]);
    const double updated = eta_[i] + b.strength * f * (ext - eta_[i]);  // eq. (17) at strength 1
    largest = std::max(largest, std::abs(updated - eta_[i]));
    eta_[i] = updated;
  }
  phi_current_ = false;
  return largest;
}

}  // namespace wavebroker::waves::fnpf
