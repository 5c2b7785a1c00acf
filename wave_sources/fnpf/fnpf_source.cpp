#include "wave_sources/fnpf/fnpf_source.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/format.hpp"
#include "common/input_error.hpp"
#include "wave_sources/fnpf/fd_stencil.hpp"

namespace wavebroker::waves::fnpf {
namespace {

/// The `width` nodes nearest to `at` and their Lagrange interpolation weights
/// l_j = prod_{m != j} (at - x_m) / (x_j - x_m) (no allocation: this runs per level and query).
struct Window {
  int start = 0, n = 0;
  std::array<double, 16> w{};
  std::size_t size() const { return static_cast<std::size_t>(n); }
};

Window window(std::span<const double> nodes, double at, int width) {
  Window win;
  win.n = std::min<int>({width, static_cast<int>(nodes.size()), 16});
  win.start = window_start(nodes, at, win.n);
  const double* x = nodes.data() + win.start;
  for (int j = 0; j < win.n; ++j) {
    double l = 1.0;
    for (int m = 0; m < win.n; ++m) {
      if (m != j) l *= (at - x[m]) / (x[j] - x[m]);
    }
    win.w[j] = l;
  }
  return win;
}

}  // namespace

FnpfSource::FnpfSource(FnpfSettings settings, WaveSourcePtr target, double scene_depth,
                       nlohmann::json description, double max_catch_up)
    : max_catch_up_(max_catch_up),
      target_(std::move(target)),
      model_(std::move(settings), target_.get()),
      depth_(scene_depth),
      description_(std::move(description)) {}

void FnpfSource::record_to(const std::string& file, int every) {
  record_ = std::make_unique<FnpfRecord>(file, model_.grid().x, model_.grid().h);
  record_every_ = every;
}

void FnpfSource::record() {
  // Filled aside and swapped in: a solve that throws leaves the stored levels as they were.
  Level next;
  next.t = model_.time();
  next.eta.assign(model_.eta().begin(), model_.eta().end());
  model_.velocities(next.u, next.w);
  newest_ = (newest_ + 1) % static_cast<int>(ring_.size());
  Level& l = ring_[newest_];
  l = std::move(next);
  if (record_ && model_.steps() % record_every_ == 0) record_->append(l.t, l.eta);
  count_ = std::min<int>(count_ + 1, static_cast<int>(ring_.size()));
}

void FnpfSource::refresh_newest() {
  if (count_ == 0) return;
  Level next;
  next.t = model_.time();
  next.eta.assign(model_.eta().begin(), model_.eta().end());
  model_.velocities(next.u, next.w);
  ring_[newest_] = std::move(next);
}

void FnpfSource::advance_to(double t) {
  if (count_ == 0) record();
  const double dt = model_.settings().dt;
  if (t - model_.time() > max_catch_up_) {
    // One call that would step the model far ahead (a swap or a hello at a late time: the model
    // starts from rest at t = 0) stalls whoever asked, the broker's other sessions included.
    throw InputError("fnpf: reaching t = " + number_text(t) + " s from the model's " +
                     number_text(model_.time()) + " s means " +
                     std::to_string(static_cast<long>((t - model_.time()) / dt)) +
                     " steps in one go, more than \"max_catch_up\" = " + number_text(max_catch_up_) +
                     " s of simulated time allows; raise it, or start with the fnpf source from t = 0");
  }
  while (ring_[newest_].t < t + 1.5 * dt) {
    if (before_step_) {
      before_step_(model_);
      refresh_newest();
    }
    model_.step();
    record();
  }
}

FnpfSource::Weights FnpfSource::time_weights(double t) const {
  if (count_ == 0 || ring_[newest_].t < t - 1e-9) {
    throw std::logic_error("fnpf: advance_to(" + number_text(t) + ") must come before queries");
  }
  Weights out;
  out.n = count_;
  std::array<double, 4> times{};
  for (int j = 0; j < count_; ++j) {
    out.level[j] = (newest_ - j + 4) % 4;
    times[j] = ring_[out.level[j]].t;
  }
  if (t < times[count_ - 1] - 1e-9) {
    throw std::domain_error("fnpf: t = " + number_text(t) +
                            " s is before the model's stored time levels (it only steps forward; "
                            "oldest " + number_text(times[count_ - 1]) + " s)");
  }
  const auto w = fd_weights(t, std::span<const double>(times.data(), count_), 0);
  std::copy(w.begin(), w.end(), out.w.begin());
  return out;
}

void FnpfSource::require_inside(double x) const {
  const SigmaGrid& g = model_.grid();
  if (x < g.x.front() - 1e-9 || x > g.x.back() + 1e-9) {
    throw std::domain_error("fnpf: x = " + number_text(x) + " m is outside the model's flume [" +
                            number_text(g.x.front()) + ", " + number_text(g.x.back()) + "] m");
  }
}

double FnpfSource::eta(double x, double t) const {
  const SigmaGrid& g = model_.grid();
  require_inside(x);
  const Weights tw = time_weights(t);
  const Window wx = window(g.x, x, g.spec.width);
  double e = 0.0;
  for (int n = 0; n < tw.n; ++n) {
    const Level& l = ring_[tw.level[n]];
    double s = 0.0;
    for (std::size_t j = 0; j < wx.size(); ++j) s += wx.w[j] * l.eta[wx.start + j];
    e += tw.w[n] * s;
  }
  return e;
}

FnpfSource::Line FnpfSource::line(double x, double t) const {
  const SigmaGrid& g = model_.grid();
  require_inside(x);
  Line l;
  l.tw = time_weights(t);
  const Window wx = window(g.x, x, g.spec.width);
  l.start = wx.start;
  l.wx.assign(wx.w.begin(), wx.w.begin() + wx.n);
  for (std::size_t j = 0; j < l.wx.size(); ++j) l.h += l.wx[j] * g.h[l.start + j];
  for (int n = 0; n < l.tw.n; ++n) {
    const Level& lev = ring_[l.tw.level[n]];
    for (std::size_t j = 0; j < l.wx.size(); ++j) l.eta[n] += l.wx[j] * lev.eta[l.start + j];
    l.surface += l.tw.w[n] * l.eta[n];  // what eta(x, t) gives, without its second pass
  }
  return l;
}

double FnpfSource::at(const Line& l, double z, bool horizontal) const {
  // Each stored level maps z to sigma with its own surface, interpolates in sigma in each of the
  // window's columns, then in x; the levels are then combined with the time weights.
  const SigmaGrid& g = model_.grid();
  double v = 0.0;
  for (int n = 0; n < l.tw.n; ++n) {
    const Level& lev = ring_[l.tw.level[n]];
    const double sigma = std::clamp((z + l.h) / (l.eta[n] + l.h), 0.0, 1.0);
    const Window ws = window(g.sigma, sigma, g.spec.width);
    const std::vector<double>& field = horizontal ? lev.u : lev.w;
    double s = 0.0;
    for (std::size_t j = 0; j < l.wx.size(); ++j) {
      const int column = g.node(l.start + static_cast<int>(j), ws.start);
      double c = 0.0;
      for (std::size_t q = 0; q < ws.size(); ++q) c += ws.w[q] * field[column + q];
      s += l.wx[j] * c;
    }
    v += l.tw.w[n] * s;
  }
  return v;
}

double FnpfSource::u(double x, double z, double t) const {
  const Line l = line(x, t);
  require_in_water(z, l.surface, l.h, "fnpf u");
  return at(l, z, true);
}

double FnpfSource::w(double x, double z, double t) const {
  const Line l = line(x, t);
  require_in_water(z, l.surface, l.h, "fnpf w");
  return at(l, z, false);
}

std::size_t FnpfSource::u_profile(double x, std::span<const double> z, double t,
                                  std::span<double> out) const {
  const Line l = line(x, t);
  std::size_t above = 0;
  for (std::size_t q = 0; q < z.size(); ++q) {
    if (z[q] > l.surface) ++above;
    const double zq = std::min(z[q], l.surface);
    require_in_water(zq, l.surface, l.h, "fnpf u");
    out[q] = at(l, zq, true);
  }
  return above;
}

bool FnpfSource::ramping(double t) const { return model_.settings().ramp.active(t); }

nlohmann::json FnpfSource::describe() const {
  nlohmann::json d = description_;
  const LaplaceStats& s = model_.stats();
  d["steps"] = model_.steps();
  d["laplace_solves"] = s.solves;
  d["iterations_per_solve"] = s.solves > 0 ? static_cast<double>(s.iterations) / s.solves : 0.0;
  d["max_iterations"] = s.max_iterations;
  d["smoothing_passes"] = s.smoothing_passes;
  d["breaking_filter_steps"] = s.breaking_filter_steps;
  d["breaking_filter_nodes"] = s.breaking_filter_nodes;
  if (record_) d["record_rows"] = record_->rows();
  return d;
}

}  // namespace wavebroker::waves::fnpf
