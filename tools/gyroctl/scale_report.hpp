#pragma once
// What `gyroctl calibrate-scale` prints: the [scale] section to paste into gyrod's
// config (with each value's sigma), the readout hints that are not config keys, every
// tick's residual from the fitted scale, and the notes (the sign is never measured).

#include <string>

#include <nlohmann/json.hpp>

#include "core/readout/scale_calibration.hpp"

namespace gyrod::tools::gyroctl {

/// The report; `source` says which frame it came from.
[[nodiscard]] std::string scale_report(const core::readout::ScaleCalibration& cal, const std::string& source,
                                       int width_px, int height_px);

/// The same as JSON: scale, sigmas, residual figures, ticks, notes.
[[nodiscard]] nlohmann::json scale_report_json(const core::readout::ScaleCalibration& cal, const std::string& source);

}  // namespace gyrod::tools::gyroctl
