#pragma once
// The circle readings of a tracking run as a CSV file (`gyroctl reading --import`, and the
// `readings` file of a set file for `gyroctl evaluate`): a header line `t_s,hz_gon`, then
// one reading per line, t in seconds on the measurement's time axis (since its first
// frame) and the horizontal circle reading in gon. Blank lines and lines starting with #
// are skipped.
//
//   t_s,hz_gon
//   5.2,308.6123
//   35.9,308.9911

#include <filesystem>
#include <string_view>
#include <vector>

#include "core/fit/readings_fit.hpp"

namespace gyrod::tools::gyroctl {

/// Throws InputError naming the file, the line and the fix.
[[nodiscard]] std::vector<core::fit::CircleReading> parse_readings_csv(std::string_view text, std::string_view name);
[[nodiscard]] std::vector<core::fit::CircleReading> read_readings_csv(const std::filesystem::path& file);

}  // namespace gyrod::tools::gyroctl
