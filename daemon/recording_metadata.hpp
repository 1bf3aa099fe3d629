#pragma once
// The metadata gyrod puts in the header of its native recordings (docs/recording-
// format.md): the capture's camera, format and controls, and the configuration a
// replay needs to read the frames as the live pipeline did (source, scale, pointer).

#include <nlohmann/json.hpp>

#include "config/config.hpp"

namespace gyrod::daemon {

/// `capture` is capture::to_json(CaptureInfo) (may be empty); "config" is added.
[[nodiscard]] nlohmann::json recording_metadata(const config::Config& config, nlohmann::json capture);

}  // namespace gyrod::daemon
