#pragma once
// `gyroctl results`: gyrod's finished measurements (RESULTS) as a table, oldest first:
// id, kind, how it ended, duration, frames (lost), mean ± sigma, period, the
// total-station readings and the note.

#include <array>
#include <string>

#include <nlohmann/json.hpp>

namespace gyrod::tools::gyroctl {

inline constexpr std::size_t kResultColumns = 10;
/// The table's column headings, and one result's cells (also the report's result line,
/// so that both show the same numbers).
[[nodiscard]] std::array<std::string, kResultColumns> result_columns_header();
[[nodiscard]] std::array<std::string, kResultColumns> result_columns(const nlohmann::json& result);

/// `results` is the RESULTS record's array. Lines end with '\n'.
[[nodiscard]] std::string results_table(const nlohmann::json& results);

}  // namespace gyrod::tools::gyroctl
