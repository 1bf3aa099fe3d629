#pragma once
// What `gyroctl export` asks gyrod for and what it says about the answer (docs/protocol.md,
// EXPORT). gyrod assigns the roles (daemon/measurement_set.hpp): listed ids take their role
// from kind and metadata (the tape-zero result; the tracking result; the gyro result with z
// is the azimuth; the gyro results without z are the settings, oldest first) and must pass
// the checks; a role named explicitly is taken whatever the checks say, and marked.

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

/// The EXPORT request: listed ids, named roles, and whether mixed [scale] settings are allowed.
[[nodiscard]] nlohmann::json export_request(const std::vector<std::string>& ids, const ExportRoles& named,
                                            bool allow_mixed_scale);

/// The lines `gyroctl export` prints about an EXPORT reply: each role and its result, what
/// is missing, what was marked or passed over and why.
[[nodiscard]] std::string export_report(const nlohmann::json& reply);

/// Writes the set of an EXPORT reply (its "set", stamped with the UTC time, `exported_by`
/// and gyrod's release) to `output`, or to stdout if it is empty or "-"; an existing file
/// needs `force`. Then export_report and the next step, on stderr when the set went to
/// stdout, else on stdout. `gyroctl export` and `gyroctl evaluate` end with it.
void write_measurement_set(const nlohmann::json& reply, const std::string& exported_by,
                           const std::string& gyrod_release, const std::string& output, bool force);

}  // namespace gyrod::tools::gyroctl
