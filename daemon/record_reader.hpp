#pragma once
// Records back from their JSON (the journal, tests): the inverse of
// record_serializer.hpp. Lenient about what it does not know (a newer gyrod may add
// fields) and strict about types: a field of the wrong type is an InputError naming it.

#include <nlohmann/json_fwd.hpp>

#include "daemon/records.hpp"

namespace gyrod::daemon {

[[nodiscard]] FitFields fit_fields_from_json(const nlohmann::json& j);
[[nodiscard]] MeasurementInfo info_from_json(const nlohmann::json& j);
[[nodiscard]] SummaryRecord summary_from_json(const nlohmann::json& j);
/// Metadata only (alpha_s, z, w1k with their sigmas, notes, circle_readings).
[[nodiscard]] MeasurementMetadata metadata_from_json(const nlohmann::json& j);
/// Where and how it was measured (latitude_deg, reading_sigma_gon, scale, source, camera).
[[nodiscard]] MeasurementContext context_from_json(const nlohmann::json& j);
/// The readings fit of a record is not read back: it is derived from the circle readings
/// (daemon/measurement_annotation.hpp).

}  // namespace gyrod::daemon
