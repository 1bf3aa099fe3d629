#pragma once
// SimulationParams <-> JSON, strictly: an unknown key or a value of the wrong type is
// an InputError naming the key path, so a typo in a parameter file never silently
// falls back to a default.

#include <nlohmann/json.hpp>

#include "sim/scene_params.hpp"

namespace gyrod::sim {

[[nodiscard]] nlohmann::json to_json(const SimulationParams& params);

/// Overlays `patch` on `params` (keys absent from `patch` keep their values).
void apply_json(SimulationParams& params, const nlohmann::json& patch);

/// Applies one `path=value` override, e.g. `scene.pointer_sigma_px=1.5` or
/// `signal.main.omega_rad_s=0.0139`; the value is parsed as JSON (strings may be bare).
void apply_override(SimulationParams& params, const std::string& assignment);

}  // namespace gyrod::sim
