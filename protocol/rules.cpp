#include "protocol/rules.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/format.hpp"
#include "protocol/protocol_error.hpp"

namespace wavebroker::protocol {
namespace {

[[noreturn]] void bad_scene(const std::string& key, const std::string& what) {
  throw ProtocolError(ErrorCode::bad_scene, "hello.scene." + key + " " + what);
}

std::string range_text(Range r, const char* unit) {
  // (appends, not operator+ on a literal: GCC 12 warns falsely about that, -Wrestrict)
  std::string text = "[";
  text.append(number_text(r.lo)).append(", ").append(number_text(r.hi)).append("] ").append(unit);
  return text;
}

void in_range(double v, Range r, const std::string& key, const char* unit, const char* note = "") {
  if (!r.holds(v)) {
    bad_scene(key, "= " + number_text(v) + " " + unit + " lies outside " + range_text(r, unit) + note);
  }
}

void position(double x, const std::string& key) {
  in_range(x, {-kPositionLimit, kPositionLimit}, key, "m");
}

void check_line(const BoundaryLine& l, double depth, const std::string& name) {
  position(l.x, name + ".x");
  if (l.z.empty()) bad_scene(name + ".z", "has no levels");
  for (std::size_t i = 0; i < l.z.size(); ++i) {
    const std::string zi = name + ".z[" + std::to_string(i) + "]";
    in_range(l.z[i], {-depth, depth}, zi, "m", " (-depth to +depth)");
    if (i > 0 && !(l.z[i] > l.z[i - 1])) {
      bad_scene(zi, "is not above " + name + ".z[" + std::to_string(i - 1) +
                        "]: levels must increase strictly");
    }
  }
}

void check_positions(const std::vector<double>& xs, const std::string& name) {
  for (std::size_t i = 0; i < xs.size(); ++i) position(xs[i], name + "[" + std::to_string(i) + "]");
}

void check_sizes(const Scene& s) {
  const std::size_t n = s.inlet.z.size() + s.outlet.z.size() + s.gauge_x.size();
  if (n > kMaxSceneValues) {
    throw ProtocolError(ErrorCode::bad_scene,
                        "hello.scene: inlet.z, outlet.z and gauge_x hold " + std::to_string(n) +
                            " values together, at most " + std::to_string(kMaxSceneValues) +
                            " allowed (so that every reply fits a frame)");
  }
  if (s.two_way_x.size() > kMaxTwoWay) {
    bad_scene("two_way_x", "has " + std::to_string(s.two_way_x.size()) + " entries, at most " +
                               std::to_string(kMaxTwoWay) + " allowed");
  }
}

// Two-way coupling needs an increasing stretch of samples longer than both relaxation ends.
void check_two_way(const TwoWaySettings& t, const std::vector<double>& x) {
  if (x.size() < 2) bad_scene("two_way", "needs at least 2 positions in hello.scene.two_way_x");
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (!(x[i] > x[i - 1])) {
      bad_scene("two_way", "needs hello.scene.two_way_x strictly increasing (entry " +
                               std::to_string(i) + ")");
    }
  }
  const double stretch = x.back() - x.front();
  if (!(t.relax_width > 0.0 && 2.0 * t.relax_width <= stretch)) {
    bad_scene("two_way.relax_width", "= " + number_text(t.relax_width) + " m must be > 0 and at most "
                                     "half of two_way_x's stretch (" + number_text(stretch) + " m)");
  }
  position(t.mask_begin, "two_way.mask[0]");
  position(t.mask_end, "two_way.mask[1]");
  if (t.mask_end < t.mask_begin) bad_scene("two_way.mask", "must be [x_begin, x_end] with x_begin <= x_end");
}

}  // namespace

std::string gauge_name(std::size_t i) {
  if (i == 0) return "WG_in";
  if (i == 1) return "WG_out";
  std::string name = "G";
  return name.append(std::to_string(i - 1));
}

bool same_time(double t, double expected, double dt) {
  const double tol = std::min(1e-9 * std::max(1.0, std::abs(expected)), 0.25 * dt);
  return std::abs(t - expected) <= tol;
}

void validate_scene(const Scene& s) {
  in_range(s.g, kGravity, "g", "m/s^2");
  in_range(s.depth, kDepth, "depth", "m");
  in_range(s.dp, {kMinDp, s.depth}, "dp", "m", " (1e-06 m to the depth)");
  in_range(s.dt_coupling, kDt, "dt_coupling", "s");
  in_range(s.t_start, {-kTimeLimit, kTimeLimit}, "t_start", "s");
  check_sizes(s);
  check_line(s.inlet, s.depth, "inlet");
  check_line(s.outlet, s.depth, "outlet");
  if (s.inlet.x == s.outlet.x) bad_scene("outlet.x", "equals inlet.x: the lines must be apart");
  check_positions(s.gauge_x, "gauge_x");
  check_positions(s.two_way_x, "two_way_x");
  if (s.absorption && s.gauge_x.size() < 2) {
    throw ProtocolError(ErrorCode::bad_scene,
                        "hello.scene.absorption: true (the default) needs the gauges WG_in = "
                        "hello.scene.gauge_x[0] and WG_out = gauge_x[1], but gauge_x has " +
                            std::to_string(s.gauge_x.size()) +
                            " entries (send \"absorption\": false for none)");
  }
  if (s.two_way) check_two_way(*s.two_way, s.two_way_x);
}

void require_finite(std::span<const double> values, const char* what, bool nan_allowed) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::isfinite(values[i]) || (nan_allowed && std::isnan(values[i]))) continue;
    throw ProtocolError(ErrorCode::non_finite,
                        std::string(what) + "[" + std::to_string(i) + "] is " + number_text(values[i]) +
                            (nan_allowed ? " (NaN marks a missing reading; infinity is not allowed)"
                                         : ""));
  }
}

void check_step(const StepRequest& r, const StepExpectation& e, const Scene& scene) {
  const std::string step = "step_request " + std::to_string(r.step);
  const auto out_of_order = [](const std::string& what) {
    throw ProtocolError(ErrorCode::step_out_of_order, what);
  };
  if (r.step != e.step) {
    out_of_order("step_request.step = " + std::to_string(r.step) + ", expected " + std::to_string(e.step));
  }
  if (!std::isfinite(r.t) || !std::isfinite(r.dt)) {
    throw ProtocolError(ErrorCode::non_finite, step + ": t or dt is not finite");
  }
  if (!kDt.holds(r.dt)) out_of_order(step + ": dt = " + number_text(r.dt) + " s lies outside " + range_text(kDt, "s"));
  if (!same_time(r.t, e.t, e.dt_previous)) {
    out_of_order(step + ": t = " + number_text(r.t) + " s, expected " + number_text(e.t) +
                 " s (t_start, then the previous t + dt)");
  }
  if (!(std::abs(r.t + r.dt) <= kTimeLimit)) {
    out_of_order(step + ": t + dt = " + number_text(r.t + r.dt) + " s leaves the protocol's time range [-" +
                 number_text(kTimeLimit) + ", " + number_text(kTimeLimit) + "] s");
  }
  if (r.eta_gauge.size() != scene.gauge_x.size() || r.eta_two_way.size() != scene.two_way_x.size()) {
    throw ProtocolError(ErrorCode::wrong_length,
                        step + ": " + std::to_string(r.eta_gauge.size()) + " gauge and " +
                            std::to_string(r.eta_two_way.size()) + " two-way values, hello declared " +
                            std::to_string(scene.gauge_x.size()) + " and " +
                            std::to_string(scene.two_way_x.size()));
  }
  require_finite(r.eta_gauge, "step_request.eta_gauge", true);  // [A4]: NaN, no water
  require_finite(r.eta_two_way, "step_request.eta_two_way", e.nan_two_way);
}

}  // namespace wavebroker::protocol
