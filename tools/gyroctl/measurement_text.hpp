#pragma once
// A started measurement (MEASUREMENT) and a finished one (SUMMARY, a RESULTS entry) in
// a few lines for people: what `gyroctl start`, `stop` and `record` print.

#include <string>

#include <nlohmann/json.hpp>

namespace gyrod::tools::gyroctl {

/// "started 20250301-101502-gyro (gyro) at 2025-03-01T10:15:02Z; alpha_s 307.2 gon\n"
[[nodiscard]] std::string started_text(const nlohmann::json& measurement);
/// Id, end, duration, frames, the mean ± sigma, frequency and period, the fit state.
[[nodiscard]] std::string summary_text(const nlohmann::json& summary);
/// The metadata fields present (alpha_s, z, w1k, note), e.g. "alpha_s 307.2 ± 0.001 gon".
[[nodiscard]] std::string metadata_text(const nlohmann::json& record);
/// The readings fit of a tracking record: "16 circle readings: w1k 0.013306 ± 1.0e-05 rad/s
/// (period 472.2 s), tracking mean 307.0987 ± 0.0023 gon", or why w1k is not there yet.
[[nodiscard]] std::string readings_text(const nlohmann::json& record);

}  // namespace gyrod::tools::gyroctl
