#pragma once
// `gyroctl results`: gyrod's finished measurements (RESULTS) as a table, oldest first:
// id, kind, how it ended, duration, frames (lost), mean ± sigma, period, the
// total-station readings and the note.

#include <string>

#include <nlohmann/json.hpp>

namespace gyrod::tools::gyroctl {

/// `results` is the RESULTS record's array. Lines end with '\n'.
[[nodiscard]] std::string results_table(const nlohmann::json& results);

}  // namespace gyrod::tools::gyroctl
