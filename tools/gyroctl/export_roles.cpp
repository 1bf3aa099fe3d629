#include "tools/gyroctl/export_roles.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace gyrod::tools::gyroctl {

namespace {

using nlohmann::json;

const json* find_result(const json& results, const std::string& id) {
  for (const json& r : results) {
    if (r.value("id", "") == id) return &r;
  }
  return nullptr;
}

void take(std::optional<std::string>& role, const char* name, const std::string& id) {
  if (role && *role != id) {
    throw InputError("two results for " + std::string(name) + " (" + *role + " and " + id +
                     "): list one, or name it with --" + name);
  }
  role = id;
}

}  // namespace

ExportRoles assign_roles(const std::vector<std::string>& ids, const ExportRoles& explicit_roles, const json& results) {
  ExportRoles roles = explicit_roles;
  for (const auto* named : {&roles.tape_zero, &roles.gyro1, &roles.gyro2, &roles.tracking, &roles.azimuth}) {
    if (*named && find_result(results, **named) == nullptr) {
      throw InputError(**named + ": no such result (gyroctl results lists them)");
    }
  }
  std::vector<std::string> settings;  // gyro results without z, in the order gyrod lists them
  for (const json& r : results) {
    const std::string id = r.value("id", "");
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) continue;
    const std::string kind = r.value("kind", "");
    if (kind == "tape-zero") {
      take(roles.tape_zero, "tape-zero", id);
    } else if (kind == "tracking") {
      take(roles.tracking, "tracking", id);
    } else if (r.contains("z")) {
      take(roles.azimuth, "azimuth", id);
    } else if (id != roles.gyro1.value_or("") && id != roles.gyro2.value_or("")) {
      settings.push_back(id);
    }
  }
  for (const auto& id : ids) {
    if (find_result(results, id) == nullptr) throw InputError(id + ": no such result (gyroctl results lists them)");
  }
  for (const auto& id : settings) {
    if (!roles.gyro1) {
      roles.gyro1 = id;
    } else if (!roles.gyro2) {
      roles.gyro2 = id;
    } else {
      throw InputError("more than two gyro results at settings (" + *roles.gyro1 + ", " + *roles.gyro2 + ", " + id +
                       "): list two, or name them with --gyro1 and --gyro2");
    }
  }
  return roles;
}

void add_roles(const ExportRoles& roles, json& request) {
  if (roles.tape_zero) request["tape_zero"] = *roles.tape_zero;
  if (roles.gyro1) request["gyro1"] = *roles.gyro1;
  if (roles.gyro2) request["gyro2"] = *roles.gyro2;
  if (roles.tracking) request["tracking"] = *roles.tracking;
  if (roles.azimuth) request["azimuth"] = *roles.azimuth;
}

}  // namespace gyrod::tools::gyroctl
