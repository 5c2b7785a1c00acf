#pragma once
// The 2D fully nonlinear potential-flow wave model (Engsig-Karup, Bingham & Lindberg 2009): the
// free surface eta(x, t) and surface potential phi_s(x, t) advanced by classical 4th-order
// Runge-Kutta with the free-surface conditions in Zakharov form
//   eta_t   = -eta_x phi_s,x + w (1 + eta_x^2)                                      (Z1)
//   phi_s,t = -g eta - (phi_s,x^2 - w^2 (1 + eta_x^2)) / 2                          (Z2)
// where w = phi_z at the surface comes from the sigma-transformed Laplace problem
// (laplace_operator.hpp), solved at every stage: GMRES preconditioned by the linearised (eta = 0)
// operator with 3-point stencils, LU-factorised once (block_tridiagonal.hpp), warm-started from
// the last solutions extrapolated in time; or a
// sparse LU of the full operator at every stage ("direct"). The linear model (eta = 0 geometry,
// eta_t = w, phi_s,t = -g eta) solves with the fixed factorised operator.
// Relaxation zones (relaxation_zone.hpp) act after each RK stage and step; optional
// Savitzky-Golay smoothing every n steps and a breaking filter (breaking_filter.hpp).
//
// Call order: construct; optionally set_state(); then step() repeatedly; velocities() gives
// u = phi_x + sigma_x phi_s and w = phi_s / d at every node for the current state (its Laplace
// solve is reused by the next step's first stage).

#include <memory>
#include <span>
#include <vector>

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "wave_sources/fnpf/bathymetry.hpp"
#include "wave_sources/fnpf/block_tridiagonal.hpp"
#include "wave_sources/fnpf/breaking_filter.hpp"
#include "wave_sources/fnpf/gmres.hpp"
#include "wave_sources/fnpf/laplace_operator.hpp"
#include "wave_sources/fnpf/relaxation_zone.hpp"
#include "wave_sources/fnpf/sigma_grid.hpp"
#include "wave_theory/ramp.hpp"
#include "wave_sources/wave_source.hpp"

namespace wavebroker::waves::fnpf {

enum class LaplaceMethod { gmres, direct };

struct LaplaceSolverSettings {
  LaplaceMethod method = LaplaceMethod::gmres;
  double tolerance = 1e-6;      ///< relative residual ||b - A phi|| / ||b||; a tighter one
                                ///< changes eta by far less than the discretisation error
  int restart = 20;
  int max_iterations = 200;     ///< per solve; not converging is an error
  int preconditioner_width = 3; ///< stencil width of the factorised operator (3: 2nd order)
  bool block_lu = true;         ///< width 3: block-tridiagonal LU; false: general sparse LU
};

struct SmoothingSettings {
  int points = 0;   ///< 0: off; else odd (e.g. 13)
  int order = 10;
  int every = 1;    ///< steps
};

struct FnpfSettings {
  SigmaGridSpec grid;
  Bathymetry bathymetry;
  double g = 9.81;
  double dt = 0.0;          ///< [s]
  bool linear = false;
  LaplaceSolverSettings solver;
  SmoothingSettings smoothing;
  BreakingFilterSettings breaking;
  std::vector<RelaxationZoneSpec> zones;
  Ramp ramp;                ///< scales the generation target
  double current = 0.0;     ///< [m/s] depth-mean current at x0 through the flume (flux walls at
                            ///< both ends carrying q = current h(x0)); 0: reflective walls
  bool relax_every_stage = true;  ///< relax each RK stage's state too (as OceanWave3D), not
                                  ///< only each step's end
};

struct LaplaceStats {
  long solves = 0;
  long iterations = 0;      ///< GMRES iterations, all solves
  int max_iterations = 0;   ///< most in one solve
  double max_residual = 0.0;
  long smoothing_passes = 0;
  long breaking_filter_steps = 0;  ///< steps in which the breaking filter acted
  long breaking_filter_nodes = 0;  ///< nodes it flagged, all steps together
};

/// A current (FnpfSettings::current): phi = Phi(x) + phi', Phi_x = q / h(x), and the model's
/// phi_s is phi_s' = phi_s - Phi; velocities() and FnpfSource return the full u.
///
/// Two-way hook (paper eqs. 17, 18): eta <- (1 - f) eta + f eta_ext over [x_begin, x_end], with
/// f = ((x - x_begin)/B)^3.5 rising over the first B metres, f = ((x_end - x)/B)^3.5 falling over
/// the last B, f = 1 between, and f = 0 in the mask [mask_begin, mask_end] (none when equal), which
/// f approaches the same way, (distance to the mask / B)^3.5 within B of it (a step in eta at the
/// mask's edge made the model's x-derivatives blow up within 3 s in the floating box run).
struct SurfaceBlend {
  double x_begin = 0.0, x_end = 0.0;   ///< [m] region covered by the external surface
  double width = 0.0;                  ///< [m] B
  double mask_begin = 0.0, mask_end = 0.0;
  /// Fraction of the difference taken where f_rel = 1, in (0, 1] (1: overwrite, eq. 17)
  double strength = 1.0;
};

class FnpfModel {
 public:
  /// `target` (not owned, may be null when there is no generation zone) gives the generation
  /// zones' eta and velocities; it must outlive the model.
  FnpfModel(FnpfSettings settings, const WaveSource* target);

  void set_state(std::span<const double> eta, std::span<const double> phi_surface, double t);
  void step();

  double time() const { return t_; }
  long steps() const { return steps_; }
  const SigmaGrid& grid() const { return grid_; }
  const FnpfSettings& settings() const { return s_; }
  std::span<const double> eta() const { return eta_; }
  std::span<const double> phi_surface() const { return phi_s_; }  ///< less Phi with a current
  const LaplaceStats& stats() const { return stats_; }

  /// u, w [m/s] at every node (index grid().node(i, k)) for the current state.
  void velocities(std::vector<double>& u, std::vector<double>& w);

  /// Blends an external surface (eta_ext at increasing x_ext, linearly interpolated) into eta;
  /// phi_s is left as it is (see the .cpp). Returns the largest |change| of eta [m].
  double blend_surface(const SurfaceBlend& b, std::span<const double> x_ext,
                       std::span<const double> eta_ext);

 private:
  void rates(std::span<const double> eta, std::span<const double> phi_s, std::span<double> deta,
             std::span<double> dphi);
  void surface_velocities(std::span<const double> phi_s);
  void solve_laplace(std::span<const double> eta, std::span<const double> phi_s);
  void relax(std::span<double> eta, std::span<double> phi_s, double t);
  void target_surface(const RelaxationZone& z, double t, std::vector<double>& eta_t,
                      std::vector<double>& phi_t) const;

  FnpfSettings s_;
  const WaveSource* target_;
  SigmaGrid grid_;
  std::vector<RelaxationZone> zones_;
  double t_ = 0.0, t_start_ = 0.0;
  long steps_ = 0, steps_at_start_ = 0;
  std::vector<double> eta_, phi_s_;
  // Laplace solve
  std::vector<double> phi_, b_, scratch_, eta_x_, eta_xx_;
  LaplaceCoefficients coef_;
  bool phi_current_ = false;  // phi_ solves the current (eta_, phi_s_)
  std::vector<double> phi_stage1_, phi_previous_;  // this and the last step's first-stage solution
  bool have_previous_ = false;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> precond_;  // linear model; wide preconditioners
  std::unique_ptr<BlockTridiagonalLU> block_pc_;             // the 3-point preconditioner
  Eigen::SparseLU<Eigen::SparseMatrix<double>> direct_;
  bool direct_analysed_ = false;
  std::unique_ptr<Gmres> gmres_;
  LaplaceStats stats_;
  std::vector<double> sg_weights_, sg_scratch_, relax_eta_, relax_phi_;
  std::vector<double> w_surface_, w_surface_previous_, u_surface_;  // at the steps' starts
  std::vector<double> current_u_, current_b_;  // a current's Phi_x per column, its rhs per node
  bool have_w_previous_ = false;
  // RK4 stages
  std::vector<double> k_eta_[4], k_phi_[4], y_eta_, y_phi_;
};

}  // namespace wavebroker::waves::fnpf
