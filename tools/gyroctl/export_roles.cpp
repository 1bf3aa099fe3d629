#include "tools/gyroctl/export_roles.hpp"

#include <array>

namespace gyrod::tools::gyroctl {

using nlohmann::json;

json export_request(const std::vector<std::string>& ids, const ExportRoles& named, bool allow_mixed_scale) {
  json request = {{"class", "EXPORT"}};
  if (!ids.empty()) request["ids"] = ids;
  if (named.tape_zero) request["tape_zero"] = *named.tape_zero;
  if (named.gyro1) request["gyro1"] = *named.gyro1;
  if (named.gyro2) request["gyro2"] = *named.gyro2;
  if (named.tracking) request["tracking"] = *named.tracking;
  if (named.azimuth) request["azimuth"] = *named.azimuth;
  if (allow_mixed_scale) request["allow_mixed_scale"] = true;
  return request;
}

std::string export_report(const json& reply) {
  std::string out;
  const json sources = reply.value("sources", json::object());
  const json marked = reply.value("marked", json::object());
  for (const char* role : {"tape_zero", "gyro1", "gyro2", "tracking", "azimuth"}) {
    if (!sources.contains(role)) continue;
    const std::string name(role);
    out += "  " + name + std::string(name.size() < 10 ? 10 - name.size() : 1, ' ') + sources.value(role, "");
    if (marked.contains(role)) out += "   MARKED: named despite the checks: " + marked.value(role, "");
    out += "\n";
  }
  const auto list = [&reply](const char* key) {
    std::string text;
    if (!reply.contains(key) || !reply.at(key).is_array()) return text;
    for (const auto& m : reply.at(key)) text += (text.empty() ? "" : ", ") + m.get<std::string>();
    return text;
  };
  if (const std::string missing = list("missing"); !missing.empty()) {
    out += "  missing   " + missing + " (no result provides them; gyroctl north computes what the rest allows)\n";
  }
  if (reply.contains("skipped") && reply.at("skipped").is_array()) {
    for (const auto& s : reply.at("skipped")) {
      out += "  not used  " + s.get<std::string>() + " (name it for its role to use it anyway)\n";
    }
  }
  if (reply.contains("notes") && reply.at("notes").is_array()) {
    for (const auto& n : reply.at("notes")) out += "  note      " + n.get<std::string>() + "\n";
  }
  return out;
}

}  // namespace gyrod::tools::gyroctl
