#pragma once
// Simulated measurements (known truth) for the tests of the shipped gyrod: rendered
// into an image-sequence directory, the acceptance checks' replay input, and the
// config tables that read the simulated scene.

#include <string>
#include <vector>

#include "sim/measurement_simulator.hpp"

namespace gyrod::daemon::testing {

/// Renders `params` into the image-sequence directory `dir` (JPEG, quality 92, as
/// gyrosim writes it); returns every frame's truth, in order.
std::vector<sim::SimulatedFrame> render_image_sequence(const std::string& dir, const sim::SimulationParams& params);

/// The [scale] and [pointer] tables of a gyrod config that reads `scene`.
[[nodiscard]] std::string scene_toml(const sim::SceneParams& scene);

}  // namespace gyrod::daemon::testing
