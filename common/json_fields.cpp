#include "common/json_fields.hpp"

#include "common/format.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

namespace wavebroker {

JsonFields::JsonFields(const nlohmann::json& obj, std::string path)
    : obj_(obj), path_(std::move(path)) {
  if (!obj_.is_object()) throw InputError(path_ + ": expected a JSON object");
}

bool JsonFields::has(std::string_view key) const { return obj_.contains(key); }

void JsonFields::fail(std::string_view key, const std::string& what) const {
  throw InputError(path(key) + ": " + what);
}

const nlohmann::json& JsonFields::any(std::string_view key) const {
  auto it = obj_.find(key);
  if (it == obj_.end()) fail(key, "missing required key");
  return *it;
}

double JsonFields::number(std::string_view key) const {
  const auto& v = any(key);
  if (!v.is_number()) fail(key, "expected a number, got " + std::string(v.type_name()));
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(key, "expected a finite number");
  return x;
}

double JsonFields::number_or(std::string_view key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

std::uint64_t JsonFields::unsigned_integer(std::string_view key) const {
  const auto& v = any(key);
  if (!v.is_number_unsigned()) fail(key, "expected a non-negative integer");
  return v.get<std::uint64_t>();
}

std::string JsonFields::string(std::string_view key) const {
  const auto& v = any(key);
  if (!v.is_string()) fail(key, "expected a string, got " + std::string(v.type_name()));
  return v.get<std::string>();
}

std::string JsonFields::string_or(std::string_view key, std::string fallback) const {
  return has(key) ? string(key) : fallback;
}

std::vector<double> JsonFields::numbers(std::string_view key, std::size_t max_size) const {
  const auto& v = any(key);
  if (!v.is_array()) fail(key, "expected an array of numbers, got " + std::string(v.type_name()));
  if (v.size() > max_size) {
    fail(key, "array has " + std::to_string(v.size()) + " entries, at most " +
                  std::to_string(max_size) + " allowed");
  }
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number()) {
      fail(std::string(key) + "[" + std::to_string(i) + "]", "expected a number");
    }
    const double x = v[i].get<double>();
    if (!std::isfinite(x)) fail(std::string(key) + "[" + std::to_string(i) + "]", "expected a finite number");
    out.push_back(x);
  }
  return out;
}

std::vector<double> JsonFields::numbers_or_empty(std::string_view key,
                                                 std::size_t max_size) const {
  return has(key) ? numbers(key, max_size) : std::vector<double>{};
}

const nlohmann::json& JsonFields::object(std::string_view key) const {
  const auto& v = any(key);
  if (!v.is_object()) fail(key, "expected an object, got " + std::string(v.type_name()));
  return v;
}

void JsonFields::only(std::initializer_list<std::string_view> allowed) const {
  for (auto it = obj_.begin(); it != obj_.end(); ++it) {
    if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end()) continue;
    std::string list;
    for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    // The key is the sender's text: as it is when it looks like a key, else a short excerpt.
    const std::string& key = it.key();
    const bool plain = !key.empty() && key.size() <= 64 &&
                       std::all_of(key.begin(), key.end(), [](char c) {
                         return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
                       });
    throw InputError(path_ + "." + (plain ? key : excerpt(key)) + ": unknown key (expected one of: " +
                     list + ")");
  }
}

}  // namespace wavebroker
