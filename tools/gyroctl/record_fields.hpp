#pragma once
// Reading optional fields of gyrod's records: a field that is absent or of another type
// is "no value", never an exception (gyrod omits fields that have no value yet).

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace gyrod::tools::gyroctl {

/// The number at `key`, or nullopt when it is absent or not a number.
[[nodiscard]] inline std::optional<double> number(const nlohmann::json& record, const char* key) {
  const auto it = record.find(key);
  if (it == record.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

/// The string at `key`, or "" when it is absent or not a string.
[[nodiscard]] inline std::string text(const nlohmann::json& record, const char* key) {
  const auto it = record.find(key);
  if (it == record.end() || !it->is_string()) return {};
  return it->get<std::string>();
}

}  // namespace gyrod::tools::gyroctl
