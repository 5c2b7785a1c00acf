#pragma once
// Two-way coupling (Verbrugghe et al. 2019, section 4.3, eqs. 17-18): the SPH client's free
// surface eta_SPH, sampled at hello.scene.two_way_x every coupling step, is blended into the bundled
// FNPF model's surface where the SPH domain lies, so that what the structure does to the wave
// (a reduced, reflected or transmitted wave) travels on in the far field.
//
//   eta <- (1 - f_rel) eta_FNPF + f_rel eta_SPH,   f_rel = ((x - x0) / B)^3.5       (17), (18)
//
// over [two_way_x.front(), two_way_x.back()], f_rel rising over the first B metres and falling
// over the last B (FnpfModel::blend_surface), and nothing in the mask around the structure
// (where the SPH surface is not a wave: the body's own faces, splashes), which f_rel approaches
// over B the same way ("relaxation functions ... close to the masked out zone", paper section
// 5; a step in f_rel at the mask's edges breaks the model there). phi_s is left alone (see
// blend_surface).
//
// Nudging. Each FNPF step of dt takes only a = 1 - exp(-dt / tau) of that change,
// eta <- eta + a f_rel (eta_SPH - eta), with tau = kTwoWayRelaxTime: the model's own propagation
// carries the wave between blends, and a partial pull follows the lagged, noisy sample better
// than the paper's overwrite (a = 1), which pins eta where phi_s stays the model's own and, past
// the mask, meets the model's unhindered wave with the body's reduced one (the FNPF model has no
// body). Decision: tau fixed at 0.05 s, about T/24 for the paper's waves; overwriting broke the
// model with a body that takes energy out (docs/decisions.md).
//
// When. Once before each FNPF step (FnpfSource::set_before_step), from the newest SPH sample.
// That sample is older than the model: the source runs at least 1.5 of its steps ahead of the
// time it serves (for its cubic time interpolation), so eta_SPH measured at t is blended into
// the model at t_m = t + dt_c + (1.5 .. 2.5) dt_FNPF; the lag t_m - t is measured and reported
// (its mean and largest). No extrapolation in time: the difference of two noisy SPH samples would
// amplify the particle noise several times, where the lag only shifts the phase (omega (t_m - t),
// about 7 degrees at T = 1.2 s, dt_c = 0.01 s, dt_FNPF = 0.012 s). Blending the difference
// eta_SPH - eta_FNPF at t instead would feed back with that lag and is unstable at f_rel = 1.
//
// Missing readings. Non-finite samples (the gauge found no water) are dropped; a step with
// fewer than two finite samples, or whose finite stretch is shorter than 2 B, is skipped and
// counted.

#include <cstdint>
#include <span>
#include <vector>

#include "protocol/messages.hpp"
#include "wave_sources/fnpf/fnpf_model.hpp"
#include "wave_sources/fnpf/fnpf_source.hpp"

namespace wavebroker::server {

/// [s] tau of the nudging (see above).
inline constexpr double kTwoWayRelaxTime = 0.05;

class TwoWayCoupling {
 public:
  struct Stats {
    std::uint64_t blends = 0;   ///< FNPF steps that got the SPH surface
    std::uint64_t skipped = 0;  ///< FNPF steps without a usable sample
    double largest_change = 0.0;  ///< [m] largest |eta change| of one blend
    double lag_sum = 0.0, lag_max = 0.0;  ///< [s] t_m - t over the blends
    double mean_lag() const { return blends ? lag_sum / static_cast<double>(blends) : 0.0; }
  };

  /// `x`: hello.scene.two_way_x (validated: increasing, longer than 2 B).
  TwoWayCoupling(const protocol::TwoWaySettings& settings, std::vector<double> x);

  /// The client's eta_SPH at x, measured at time t [s] (the step request's).
  void sample(double t, std::span<const double> eta_sph);
  /// Blends into this source's model before each of its steps from now on.
  void attach(waves::fnpf::FnpfSource& source);
  /// One blend into `model` (what the attached hook does).
  void blend(waves::fnpf::FnpfModel& model);

  const Stats& stats() const { return stats_; }

 private:
  protocol::TwoWaySettings s_;
  std::vector<double> x_;
  std::vector<double> eta_;  // newest sample (NaN: none yet)
  double t_ = 0.0;
  bool have_ = false;
  std::vector<double> xs_, ext_;  // the finite samples of one blend
  Stats stats_;
};

}  // namespace wavebroker::server
