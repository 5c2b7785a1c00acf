#include "server/accuracy_monitor.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>

#include "protocol/rules.hpp"

namespace wavebroker::server {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(double a, double b) { return b > 0.0 ? a / b : kNaN; }

}  // namespace

AccuracyMonitor::AccuracyMonitor(std::size_t n_gauge, double window, double h)
    : window_(window), h_(h), gauges_(n_gauge) {
  assert(window > 0.0 && h > 0.0);
  last_.h = h;
}

bool AccuracyMonitor::add(double t, std::span<const double> measured,
                          std::span<const double> target) {
  assert(measured.size() == gauges_.size() && target.size() == gauges_.size());
  bool closed = false;
  // Same relative tolerance as the protocol's step times, so t_start + k T closes a window.
  if (open_ && t - t_begin_ >= window_ - 1e-9 * std::max(1.0, std::abs(t))) {
    close();
    closed = true;
  }
  if (!open_) {
    open_ = true;
    t_begin_ = t;
  }
  t_last_ = t;
  for (std::size_t i = 0; i < gauges_.size(); ++i) {
    Sums& s = gauges_[i];
    if (t < s.start) continue;
    const double m = measured[i], g = target[i];
    s.target.add(g);
    if (!std::isfinite(m)) {
      ++s.non_finite;
      continue;
    }
    const double e = m - g;
    ++s.n;
    s.e += e;
    s.e2 += e * e;
    s.max_e = std::max(s.max_e, std::abs(e));
    s.target2 += g * g;
    s.measured.add(m);
  }
  return closed;
}

void AccuracyMonitor::set_start(std::size_t i, double t) {
  assert(i < gauges_.size());
  gauges_[i].start = t;
}

bool AccuracyMonitor::finish() {
  if (!open_) return false;
  close();
  return true;
}

void AccuracyMonitor::close() {
  last_.t_begin = t_begin_;
  last_.t_end = t_last_;
  last_.gauges.resize(gauges_.size());
  for (std::size_t i = 0; i < gauges_.size(); ++i) {
    Sums& s = gauges_[i];
    GaugeCheck& c = last_.gauges[i];
    const double n = static_cast<double>(s.n);
    c.samples = s.n;
    c.checks_from = s.start;
    c.non_finite = s.non_finite;
    c.rms_error = s.n ? std::sqrt(s.e2 / n) : kNaN;
    c.max_error = s.n ? s.max_e : kNaN;
    c.mean_error = s.n ? s.e / n : kNaN;
    c.rms_target = s.n ? std::sqrt(s.target2 / n) : kNaN;
    c.waves_measured = s.measured.waves;
    c.waves_target = s.target.waves;
    c.H_measured = s.measured.mean_height();
    c.H_target = s.target.mean_height();
    c.k_d = s.measured.waves && s.target.waves ? ratio(c.H_measured, c.H_target) : kNaN;
    // Start the next window; the crossing trackers keep the wave in progress.
    s.n = s.non_finite = 0;
    s.e = s.e2 = s.max_e = s.target2 = 0.0;
    s.measured.clear_totals();
    s.target.clear_totals();
  }
  last_.reflection_in = gauges_.empty() ? kNaN : ratio(last_.gauges[0].rms_error,
                                                       last_.gauges[0].rms_target);
  open_ = false;
}

GaugeVerdict gauge_verdict(const GaugeCheck& g, const CheckTargets& targets) {
  GaugeVerdict v;
  v.k_d = g.k_d;
  v.rms_over_H = g.samples ? ratio(g.rms_error, g.H_target) : kNaN;
  v.k_d_pass = v.k_d >= targets.k_d_low && v.k_d <= targets.k_d_high;
  v.rms_pass = v.rms_over_H <= targets.rms_over_H_max;
  return v;
}

bool GaugeVerdict::pass() const {
  const bool kd_known = std::isfinite(k_d), rms_known = std::isfinite(rms_over_H);
  return (kd_known || rms_known) && (!kd_known || k_d_pass) && (!rms_known || rms_pass);
}

std::vector<std::string> check_lines(const CheckWindow& w, const CheckTargets& targets) {
  std::vector<std::string> out;
  const auto figure = [](double value, bool pass, const char* format) {
    if (!std::isfinite(value)) return std::string("n/a");
    char buf[48];
    std::snprintf(buf, sizeof buf, format, value);
    return std::string(buf) + (pass ? " PASS" : " FAIL");
  };
  for (std::size_t i = 0; i < w.gauges.size(); ++i) {
    const GaugeCheck& g = w.gauges[i];
    if (g.samples == 0 && g.non_finite == 0) continue;  // not started (or nothing measured)
    const GaugeVerdict v = gauge_verdict(g, targets);
    char head[96], tail[96];
    std::snprintf(head, sizeof head, "%s t %.4g-%.4g s: K_D ", protocol::gauge_name(i).c_str(),
                  w.t_begin, w.t_end);
    std::snprintf(tail, sizeof tail, " (%.3g-%.3g), RMS ", targets.k_d_low, targets.k_d_high);
    std::string line = head + figure(v.k_d, v.k_d_pass, "%.3f") + tail +
                       figure(v.rms_over_H, v.rms_pass, "%.3g H");
    std::snprintf(tail, sizeof tail, " (<= %.3g H)", targets.rms_over_H_max);
    line += tail;
    if (g.non_finite) line += ", " + std::to_string(g.non_finite) + " readings not finite";
    out.push_back(std::move(line));
  }
  return out;
}

}  // namespace wavebroker::server
