#include "sph_client/case/case_keys.hpp"

#include <cmath>

namespace wavebroker::sph {

double positive(const JsonFields& f, const char* key) {
  const double v = f.number(key);
  if (!(v > 0.0) || !std::isfinite(v)) f.fail(key, "expected a positive number");
  return v;
}

double positive_or(const JsonFields& f, const char* key, double fallback) {
  return f.has(key) ? positive(f, key) : fallback;
}

double non_negative_or(const JsonFields& f, const char* key, double fallback) {
  if (!f.has(key)) return fallback;
  const double v = f.number(key);
  if (!(v >= 0.0) || !std::isfinite(v)) f.fail(key, "expected a number >= 0");
  return v;
}

bool boolean_or(const JsonFields& f, const char* key, bool fallback) {
  if (!f.has(key)) return fallback;
  if (!f.any(key).is_boolean()) f.fail(key, "expected true or false");
  return f.any(key).get<bool>();
}

int integer_or(const JsonFields& f, const char* key, int lo, int hi, int fallback) {
  if (!f.has(key)) return fallback;
  const double v = f.number(key);
  if (!(v >= lo && v <= hi && v == std::floor(v))) {
    f.fail(key, "expected an integer " + std::to_string(lo) + "-" + std::to_string(hi));
  }
  return static_cast<int>(v);
}

Vec<2> vec2(const JsonFields& f, const char* key) {
  const auto v = f.numbers(key, 2);
  if (v.size() != 2) f.fail(key, "expected [x, z]");
  const Vec<2> x(v[0], v[1]);
  if (!x.allFinite()) f.fail(key, "expected finite numbers");
  return x;
}

std::vector<Vec<2>> points(const JsonFields& f, const char* key, std::size_t max_points) {
  const auto& arr = f.any(key);
  if (!arr.is_array() || arr.size() > max_points) f.fail(key, "expected an array of [x, z] points");
  std::vector<Vec<2>> out;
  for (std::size_t k = 0; k < arr.size(); ++k) {
    const auto& p = arr[k];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
      f.fail(key, "point " + std::to_string(k) + ": expected [x, z]");
    }
    out.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  return out;
}

const nlohmann::json& array_of(const JsonFields& f, const char* key, std::size_t max_items,
                               const char* what) {
  const auto& arr = f.any(key);
  if (!arr.is_array() || arr.size() > max_items) {
    f.fail(key, std::string("expected an array of ") + what + " (at most " +
                    std::to_string(max_items) + ")");
  }
  return arr;
}

std::string item_path(const JsonFields& f, const char* key, std::size_t k) {
  return f.path(key) + "[" + std::to_string(k) + "]";
}

}  // namespace wavebroker::sph
