#pragma once
// Where and how a measurement is taken (MeasurementContext): the site's latitude and
// reading sigma, the [scale] settings its positions are read with, and its source (the
// camera and its identity, a recording's file, or the simulator). Stored with the
// measurement when it starts, so that an export later uses what the measurement used,
// not whichever gyrod answers EXPORT.

#include <nlohmann/json.hpp>

#include "config/config.hpp"
#include "daemon/records.hpp"

namespace gyrod::daemon {

/// `capture_metadata`: Pipeline::capture_metadata() (the camera's card and bus, if known).
[[nodiscard]] MeasurementContext measurement_context(const config::Config& config,
                                                     const nlohmann::json& capture_metadata);

}  // namespace gyrod::daemon
