#pragma once
// Typed reads of case-file keys on top of JsonFields (common/json_fields.hpp): each checks the
// value and fails with the key's path ("case.physics.c0: expected a positive number").

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "common/json_fields.hpp"
#include "sph_client/sph/vec.hpp"

namespace wavebroker::sph {

/// A finite number > 0.
double positive(const JsonFields& f, const char* key);
/// positive(), or fallback when the key is absent.
double positive_or(const JsonFields& f, const char* key, double fallback);
/// A finite number >= 0, or fallback when the key is absent.
double non_negative_or(const JsonFields& f, const char* key, double fallback);
/// true or false, or fallback when the key is absent.
bool boolean_or(const JsonFields& f, const char* key, bool fallback);
/// A whole number in [lo, hi], or fallback when the key is absent.
int integer_or(const JsonFields& f, const char* key, int lo, int hi, int fallback);
/// [x, z] of finite numbers [m].
Vec<2> vec2(const JsonFields& f, const char* key);
/// An array of [x, z] points, at most max_points of them.
std::vector<Vec<2>> points(const JsonFields& f, const char* key, std::size_t max_points);
/// An array of objects, at most max_items; throws naming the key otherwise.
const nlohmann::json& array_of(const JsonFields& f, const char* key, std::size_t max_items,
                               const char* what);
/// "<path>.<key>[k]".
std::string item_path(const JsonFields& f, const char* key, std::size_t k);

/// One of the named values, or fallback when the key is absent; an unknown name fails listing
/// the known ones.
template <class E>
E choice(const JsonFields& f, const char* key, E fallback,
         std::initializer_list<std::pair<const char*, E>> options) {
  if (!f.has(key)) return fallback;
  const std::string v = f.string(key);
  std::string names;
  for (const auto& [name, value] : options) {
    if (v == name) return value;
    names += names.empty() ? name : std::string(", ") + name;
  }
  f.fail(key, "unknown value \"" + v + "\" (expected one of " + names + ")");
}

}  // namespace wavebroker::sph
