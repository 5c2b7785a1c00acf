#include "server/accuracy_monitor.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>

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

std::string check_summary(const CheckWindow& w) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "t = [%.4g, %.4g] s, h = %.3g m", w.t_begin, w.t_end, w.h);
  std::string out = buf;
  for (std::size_t i = 0; i < w.gauges.size(); ++i) {
    const GaugeCheck& g = w.gauges[i];
    if (g.samples == 0 && g.non_finite == 0 && w.t_end < g.checks_from) {
      std::snprintf(buf, sizeof buf, "; WG%zu: checked from t = %.3g s (wave arrival)", i,
                    g.checks_from);
      out += buf;
      continue;
    }
    std::snprintf(buf, sizeof buf, "; WG%zu: rms %.3g mm = %.3g h, max %.3g mm = %.3g h, K_D ", i,
                  1e3 * g.rms_error, g.rms_error / w.h, 1e3 * g.max_error, g.max_error / w.h);
    out += buf;
    if (std::isfinite(g.k_d)) {
      std::snprintf(buf, sizeof buf, "%.3f", g.k_d);
      out += buf;
    } else {
      out += "n/a";  // no complete wave in the window
    }
    std::snprintf(buf, sizeof buf, ", drift %+.3g mm", 1e3 * g.mean_error);
    out += buf;
    if (g.non_finite) out += ", " + std::to_string(g.non_finite) + " readings not finite";
  }
  if (!w.gauges.empty() && std::isfinite(w.reflection_in)) {
    std::snprintf(buf, sizeof buf, "; reflection at the inlet ~ %.1f %% (estimate)",
                  100.0 * w.reflection_in);
    out += buf;
  }
  return out;
}

std::vector<std::string> check_warnings(const CheckWindow& w) {
  std::vector<std::string> out;
  char buf[160];
  for (std::size_t i = 0; i < w.gauges.size(); ++i) {
    const GaugeCheck& g = w.gauges[i];
    if (g.non_finite) {
      std::snprintf(buf, sizeof buf, "WG%zu: %llu of %llu readings not finite", i,
                    static_cast<unsigned long long>(g.non_finite),
                    static_cast<unsigned long long>(g.non_finite + g.samples));
      out.emplace_back(buf);
    }
    if (g.samples && !(std::isfinite(g.rms_error) && std::isfinite(g.max_error) &&
                       std::isfinite(g.mean_error))) {
      std::snprintf(buf, sizeof buf, "WG%zu: error figures are not finite", i);
      out.emplace_back(buf);
    } else if (g.samples && g.max_error > w.h) {
      std::snprintf(buf, sizeof buf, "WG%zu: max |eta - eta_target| = %.3g mm exceeds h = %.3g mm",
                    i, 1e3 * g.max_error, 1e3 * w.h);
      out.emplace_back(buf);
    }
  }
  return out;
}

}  // namespace wavebroker::server
