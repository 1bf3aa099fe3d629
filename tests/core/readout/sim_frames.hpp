#pragma once
// Test helpers: simulated display frames with the pointer exactly where a test wants
// it, and the readout config a surveyor would write for the scene.

#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "core/readout/readout_config.hpp"
#include "sim/display_renderer.hpp"
#include "sim/scene_params.hpp"

namespace gyrod::core::readout::testing {

inline sim::SceneParams scene_preset(const char* name) {
  sim::SceneParams scene;
  sim::apply_scene_preset(scene, name);
  return scene;
}

/// Renders frames of one scene with the pointer exactly where a test wants it (still,
/// no exposure smear). Keeps its renderer: building one costs milliseconds.
class FrameMaker {
 public:
  explicit FrameMaker(const sim::SceneParams& scene) : renderer_(scene) {}

  [[nodiscard]] cv::Mat at(double x_px, std::uint64_t seed = 1, double display_shift_px = 0.0, double gain = 1.0) {
    sim::FrameExposure exposure;
    exposure.pointer_x_px[0] = x_px + display_shift_px;
    exposure.sample_count = 1;
    exposure.display_shift_px = display_shift_px;
    exposure.illumination_gain = gain;
    exposure.noise_seed = seed;
    cv::Mat image;
    renderer_.render(exposure, image);
    return image;
  }

 private:
  sim::DisplayRenderer renderer_;
};

/// One frame (a renderer of its own; use FrameMaker for many).
inline cv::Mat render_at(const sim::SceneParams& scene, double x_px, std::uint64_t seed = 1,
                         double display_shift_px = 0.0, double gain = 1.0) {
  return FrameMaker(scene).at(x_px, seed, display_shift_px, gain);
}

/// The config a surveyor would write for the scene. Linear by default: most tests look
/// at single frames, and the tick scale needs its first frames to learn the ticks.
inline ReadoutConfig config_for(const sim::SceneParams& scene, ScaleMode mode = ScaleMode::linear) {
  ReadoutConfig c;
  c.scale.mode = mode;
  c.scale.zero_px = scene.scale.zero_px;
  c.scale.px_per_incr = scene.scale.px_per_incr;
  c.scale.sign = scene.scale.sign;
  c.pointer_rows = {scene.pointer_top_px, scene.pointer_bottom_px};
  c.polarity = scene.polarity == sim::Polarity::dark_on_bright ? Polarity::dark : Polarity::bright;
  return c;
}

}  // namespace gyrod::core::readout::testing
