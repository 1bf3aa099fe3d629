#include "sim/scene_params.hpp"

#include <string>

#include "core/error.hpp"

namespace gyrod::sim {

void apply_signal_preset(SimulationParams& params, std::string_view name) {
  if (name == "gyro") {
    params.signal = core::OscillationModel::paper_gyro();
  } else if (name == "tape-zero") {
    params.signal = core::OscillationModel::paper_tape_zero();
  } else {
    throw InputError("unknown signal preset '" + std::string(name) +
                     "': use 'gyro' (Table 2 gyro set) or 'tape-zero' (Table 2 tape-zero set)");
  }
}

void apply_scene_preset(SceneParams& scene, std::string_view name) {
  if (name == "clean") {
    scene = SceneParams{};
  } else if (name == "hard") {
    scene = SceneParams{};
    // The hard scene: ticks inside the pointer rows, JPEG q75, 2 % flicker,
    // a wider pointer and more noise.
    scene.pointer_top_px = 150;
    scene.pointer_bottom_px = 240;
    scene.jpeg_quality = 75;
    scene.flicker_fraction = 0.02;
    scene.pointer_sigma_px = 1.5;
    scene.read_noise_dn = 3.0;
  } else {
    throw InputError("unknown scene preset '" + std::string(name) + "': use 'clean' or 'hard'");
  }
}

}  // namespace gyrod::sim
