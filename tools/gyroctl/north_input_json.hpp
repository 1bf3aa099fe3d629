#pragma once
// The measurement-set file of `gyroctl north` (docs/north.md): a JSON object whose
// quantities are {"value": x, "sigma": s}, plus latitude_deg, scale_sign and a free
// "meta" object. Read strictly: an unknown or duplicate key, a wrong type or a missing
// part is an InputError naming the key, so a typo never silently drops an input.

#include <filesystem>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/north/north_inputs.hpp"

namespace gyrod::tools::gyroctl {

/// A measurement-set file: its inputs and its free-form "meta" object (an export's
/// provenance: the results used, and the roles marked because they were named despite
/// the checks).
struct MeasurementSetFile {
  core::north::NorthInputs inputs;
  nlohmann::json meta = nlohmann::json::object();
};

/// Parses the text of a measurement set. Values are checked by the core (solve_north).
[[nodiscard]] MeasurementSetFile parse_measurement_set(std::string_view text);
[[nodiscard]] core::north::NorthInputs parse_north_inputs(std::string_view text);

/// Reads and parses `file` ("-": stdin); SystemError if it cannot be read.
[[nodiscard]] MeasurementSetFile read_measurement_set(const std::filesystem::path& file);
[[nodiscard]] core::north::NorthInputs read_north_inputs(const std::filesystem::path& file);

/// The measurement set as a file (the inverse of parse_north_inputs): for exports.
[[nodiscard]] nlohmann::ordered_json north_inputs_to_json(const core::north::NorthInputs& inputs,
                                                          const nlohmann::json& meta = nlohmann::json::object());

}  // namespace gyrod::tools::gyroctl
