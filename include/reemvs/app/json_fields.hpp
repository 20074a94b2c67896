#pragma once
// Fields of a JSON file that something other than this process wrote (a run's
// metrics.json, a campaign's summary): a field that is missing or of another
// type reads as the default, never throws, so that one damaged file cannot
// take down a report, a comparison or a page.
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

namespace reemvs {

// A run's metrics.json is a few kB; beyond this a file is not one.
inline constexpr std::uintmax_t kMaxMetricsBytes = 16 << 20;

// j[key] when j is an object holding key, else a null value.
inline const nlohmann::json& fieldAt(const nlohmann::json& j, const char* key) {
  static const nlohmann::json none;
  if (!j.is_object()) return none;
  const auto it = j.find(key);
  return it == j.end() ? none : *it;
}
inline double numberAt(const nlohmann::json& j, const char* key, double def = NAN) {
  const nlohmann::json& v = fieldAt(j, key);
  return v.is_number() ? v.get<double>() : def;
}
inline std::string textAt(const nlohmann::json& j, const char* key, const std::string& def = "") {
  const nlohmann::json& v = fieldAt(j, key);
  return v.is_string() ? v.get<std::string>() : def;
}

}  // namespace reemvs
