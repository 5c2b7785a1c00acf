#include "wave_sources/spec_keys.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "common/format.hpp"

namespace wavebroker::waves {

double positive_key(const JsonFields& f, const char* key) {
  const double v = f.number(key);
  if (!(v > 0.0)) f.fail(key, "must be positive, got " + number_text(v));
  return v;
}

void check_scene_depth(const JsonFields& f, double depth) {
  if (f.has("depth") && std::abs(f.number("depth") - depth) > 1e-9 * depth) {
    f.fail("depth", "is " + number_text(f.number("depth")) + " m but the scene's depth is " +
                        number_text(depth) + " m");
  }
}

int direction_key(const JsonFields& f) {
  const double dir = f.number_or("direction", 1.0);
  if (dir != 1.0 && dir != -1.0) f.fail("direction", "must be 1 (towards +x) or -1");
  return static_cast<int>(dir);
}

MeanCurrent current_key(const JsonFields& f) {
  const std::string current = f.string_or("current", "eulerian");
  if (current == "eulerian") return MeanCurrent::eulerian;
  if (current == "mass_transport") return MeanCurrent::mass_transport;
  f.fail("current", "must be \"eulerian\" (zero Eulerian mean current) or \"mass_transport\" "
                    "(zero depth-mean mass transport, closed flume), got " + excerpt(current));
}

RegularKeys read_regular(const JsonFields& f, double depth) {
  RegularKeys r{};
  r.H = positive_key(f, "H");
  r.T = positive_key(f, "T");
  if (!std::isfinite(2.0 * std::numbers::pi / r.T)) f.fail("T", "is too small to be a wave period");
  check_scene_depth(f, depth);
  r.phase = f.number_or("phase", 0.0);
  r.direction = direction_key(f);
  r.ramp_periods = f.number_or("ramp_periods", 0.0);
  if (r.ramp_periods < 0.0) f.fail("ramp_periods", "must not be negative");
  if (r.H > 0.78 * depth) {
    f.fail("H", "H/d = " + number_text(r.H / depth) +
                    " exceeds the depth-limited breaking criterion H/d <= 0.78");
  }
  return r;
}

}  // namespace wavebroker::waves
