#pragma once
// Which result plays which role in the measurement set `gyroctl north` reads
// (docs/protocol.md, EXPORT): from the ids the surveyor lists, by their kind and
// metadata (the tape-zero result; the tracking result; the gyro result with z is the
// azimuth; the other gyro results, oldest first, are settings 1 and 2), plus roles
// named explicitly. gyrod picks the latest suitable result for any role left open.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gyrod::tools::gyroctl {

struct ExportRoles {
  std::optional<std::string> tape_zero;
  std::optional<std::string> gyro1;
  std::optional<std::string> gyro2;
  std::optional<std::string> tracking;
  std::optional<std::string> azimuth;
};

/// `results`: the RESULTS array (oldest first). Throws InputError naming the id or the
/// role: an unknown id, two results for one role, an id of the wrong kind for its role.
[[nodiscard]] ExportRoles assign_roles(const std::vector<std::string>& ids, const ExportRoles& explicit_roles,
                                       const nlohmann::json& results);

/// The EXPORT request's role fields.
void add_roles(const ExportRoles& roles, nlohmann::json& request);

}  // namespace gyrod::tools::gyroctl
