#include "sph_client/sph/boundary_values.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

#include "common/format.hpp"
#include "common/input_error.hpp"

namespace wavebroker::sph {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}

}  // namespace

double VelocityProfile::at(double z_m) const {
  const std::size_t K = z.size();
  if (K == 0) return 0.0;
  if (!(z_m > z.front())) return u.front();  // also NaN: the lowest level
  if (z_m >= z.back()) return u.back();
  // First level above z_m: z[k-1] < z_m <= z[k].
  const std::size_t k =
      static_cast<std::size_t>(std::lower_bound(z.begin(), z.end(), z_m) - z.begin());
  const double s = (z_m - z[k - 1]) / (z[k] - z[k - 1]);
  return u[k - 1] + (u[k] - u[k - 1]) * s;
}

void VelocityProfile::validate(const char* where) const {
  const std::string w(where);
  require(!z.empty(), w + ".u.z: expected at least one level");
  require(z.size() == u.size(), w + ".u: expected as many velocities as levels (" +
                                    std::to_string(z.size()) + " levels, " +
                                    std::to_string(u.size()) + " velocities)");
  for (std::size_t k = 0; k < z.size(); ++k) {
    require(std::isfinite(z[k]) && std::isfinite(u[k]),
            w + ".u: non-finite value at level " + std::to_string(k));
    require(k == 0 || z[k] > z[k - 1],
            w + ".u.z: expected strictly ascending levels at index " + std::to_string(k));
  }
}

VelocityProfile VelocityProfile::uniform(double u_m_s) { return {{0.0}, {u_m_s}}; }

namespace {

void validate_values(const ZoneValues& v, const char* where) {
  v.u.validate(where);
  require(std::isfinite(v.eta), std::string(where) + ".eta: expected a finite number [m]");
}

}  // namespace

ZoneValuesSource::ZoneValuesSource(ZoneValues constant) {
  validate_values(constant, "open_boundary.values");
  f_ = [v = std::move(constant)](double) { return v; };
}

ZoneValuesSource::ZoneValuesSource(Function f) : f_(std::move(f)) {
  require(static_cast<bool>(f_), "open_boundary.values: expected a function of time");
}

void ZoneValuesSource::set_levels(double t0, ZoneValues v0, double t1, ZoneValues v1) {
  require(std::isfinite(t0) && std::isfinite(t1) && t1 > t0,
          "open_boundary.levels: expected t0 < t1, got t0 = " + number_text(t0) +
              " s, t1 = " + number_text(t1) + " s");
  validate_values(v0, "open_boundary.levels.v0");
  validate_values(v1, "open_boundary.levels.v1");
  require(v0.u.z == v1.u.z, "open_boundary.levels: expected the same z levels at t0 and t1");
  t0_ = t0;
  t1_ = t1;
  v0_ = std::move(v0);
  v1_ = std::move(v1);
  levels_ = true;
}

double ZoneValuesSource::weight(double t) const {
  if (!levels_) return 0.0;
  const double s = (t - t0_) / (t1_ - t0_);
  return std::clamp(s, 0.0, 1.0);  // NaN t: clamp returns NaN; caught below
}

ZoneValues ZoneValuesSource::at(double t) const {
  if (!levels_) {
    ZoneValues v = f_(t);
    validate_values(v, "open_boundary.values(t)");
    return v;
  }
  const double s = weight(t);
  if (s == 0.0) return v0_;  // exact at the ends, bit for bit
  if (s == 1.0) return v1_;
  const double r = 1.0 - s;
  ZoneValues v = v0_;
  for (std::size_t k = 0; k < v.u.u.size(); ++k) v.u.u[k] = r * v0_.u.u[k] + s * v1_.u.u[k];
  v.eta = r * v0_.eta + s * v1_.eta;
  return v;
}

}  // namespace wavebroker::sph
