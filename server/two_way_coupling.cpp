#include "server/two_way_coupling.hpp"

#include <algorithm>
#include <cmath>

namespace wavebroker::server {

TwoWayCoupling::TwoWayCoupling(const protocol::TwoWaySettings& settings, std::vector<double> x)
    : s_(settings), x_(std::move(x)), eta_(x_.size(), 0.0) {}

void TwoWayCoupling::sample(double t, std::span<const double> eta_sph) {
  eta_.assign(eta_sph.begin(), eta_sph.end());
  t_ = t;
  have_ = true;
}

void TwoWayCoupling::attach(waves::fnpf::FnpfSource& source) {
  source.set_before_step([this](waves::fnpf::FnpfModel& m) { blend(m); });
}

void TwoWayCoupling::blend(waves::fnpf::FnpfModel& model) {
  xs_.clear();
  ext_.clear();
  if (have_) {
    const double half = 0.5 * s_.filter_width;
    for (std::size_t i = 0; i < x_.size(); ++i) {
      if (!std::isfinite(eta_[i])) continue;
      double sum = 0.0;
      int n = 0;
      // The window [x_i - w/2, x_i + w/2] over the finite samples (samples are increasing in x).
      for (std::size_t j = i; j < x_.size() && x_[j] <= x_[i] + half; ++j) {
        if (std::isfinite(eta_[j])) sum += eta_[j], ++n;
      }
      for (std::size_t j = i; j-- > 0 && x_[j] >= x_[i] - half;) {
        if (std::isfinite(eta_[j])) sum += eta_[j], ++n;
      }
      xs_.push_back(x_[i]);
      ext_.push_back(sum / n);
    }
  }
  if (xs_.size() < 2 || 2.0 * s_.relax_width > xs_.back() - xs_.front()) {
    ++stats_.skipped;
    return;
  }
  waves::fnpf::SurfaceBlend b;
  b.x_begin = xs_.front();
  b.x_end = xs_.back();
  b.width = s_.relax_width;
  b.mask_begin = s_.mask_begin;
  b.mask_end = s_.mask_end;
  // Nudging: a fraction of the difference per step, the same per second whatever the step.
  if (s_.relax_time > 0.0) b.strength = -std::expm1(-model.settings().dt / s_.relax_time);
  const double change = model.blend_surface(b, xs_, ext_);
  const double lag = model.time() - t_;
  ++stats_.blends;
  stats_.largest_change = std::max(stats_.largest_change, change);
  stats_.lag_sum += lag;
  stats_.lag_max = std::max(stats_.lag_max, lag);
}

}  // namespace wavebroker::server
