#include "tools/gyroctl/export_roles.hpp"

#include <array>
#include <chrono>
#include <iostream>

#include "daemon/utc_time.hpp"
#include "tools/gyroctl/command_support.hpp"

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

void write_measurement_set(const json& reply, const std::string& exported_by, const std::string& gyrod_release,
                           const std::string& output, bool force) {
  json set = reply.at("set");
  json& meta = set["meta"];
  meta["exported_utc"] = daemon::utc_iso8601(std::chrono::system_clock::now());
  meta["exported_by"] = exported_by;
  meta["gyrod"] = gyrod_release;
  const std::string text = set.dump(2) + "\n";
  const bool to_stdout = output.empty() || output == "-";
  std::ostream& info = to_stdout ? std::cerr : std::cout;
  if (to_stdout) {
    std::cout << text;
  } else {
    write_file_whole(output, text, force);
    info << "wrote the measurement set to " << output << '\n';
  }
  info << export_report(reply) << "next: gyroctl north " << (to_stdout ? "FILE" : output) << '\n';
}

}  // namespace gyrod::tools::gyroctl
