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
    for (std::size_t i = 0; i < x_.size(); ++i) {
      if (!std::isfinite(eta_[i])) continue;
      xs_.push_back(x_[i]);
      ext_.push_back(eta_[i]);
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
  b.strength = -std::expm1(-model.settings().dt / kTwoWayRelaxTime);
  const double change = model.blend_surface(b, xs_, ext_);
  const double lag = model.time() - t_;
  ++stats_.blends;
  stats_.largest_change = std::max(stats_.largest_change, change);
  stats_.lag_sum += lag;
  stats_.lag_max = std::max(stats_.lag_max, lag);
}

}  // namespace wavebroker::server
