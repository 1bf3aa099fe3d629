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
/// Metadata only (alpha_s, z, w1k with their sigmas, note).
[[nodiscard]] MeasurementMetadata metadata_from_json(const nlohmann::json& j);

}  // namespace gyrod::daemon
