#include "bench/readout/sim_scene_truth.hpp"

#include <cmath>

#include "core/error.hpp"
#include "sim/display_renderer.hpp"

namespace gyrod::bench {

core::readout::ReadoutConfig readout_config_for(const sim::SceneParams& scene) {
  core::readout::ReadoutConfig c;
  c.scale.zero_px = scene.scale.zero_px;
  c.scale.px_per_incr = scene.scale.px_per_incr;
  c.scale.sign = scene.scale.sign;
  c.pointer_rows = {scene.pointer_top_px, scene.pointer_bottom_px};
  c.polarity =
      scene.polarity == sim::Polarity::dark_on_bright ? core::readout::Polarity::dark : core::readout::Polarity::bright;
  return c;
}

std::vector<int> tick_columns(const sim::SceneParams& scene, double half_width_px) {
  std::vector<int> columns;
  for (int x = 0; x < scene.width_px; ++x) {
    const double k = (x - scene.scale.zero_px) / scene.scale.px_per_incr;
    const double distance = std::abs(k - std::round(k)) * scene.scale.px_per_incr;
    if (distance < half_width_px) {
      columns.push_back(x);
    }
  }
  return columns;
}

bool ticks_in_pointer_rows(const sim::SceneParams& scene) {
  return scene.pointer_top_px < scene.tick_bottom_px && scene.pointer_bottom_px > scene.long_tick_top_px;
}

SceneBound::SceneBound(const sim::SceneParams& scene) : scene_(scene), masked_(tick_columns(scene, 2.0)) {
  if (scene.polarity != sim::Polarity::dark_on_bright || scene.black_dn != 0.0) {
    throw InputError("SceneBound: only dark pointers on a ground with black_dn = 0 (the benchmark's scenes)");
  }
  // Band means of the noise-free light without the pointer: bare, and with the ticks.
  auto band_mean = [&](bool ticks) {
    sim::SceneParams s = scene;
    s.pointer_depth = 0.0;
    s.digits = false;
    if (!ticks) s.tick_depth = 0.0;
    sim::DisplayRenderer renderer(s);
    sim::FrameExposure exposure;
    exposure.pointer_x_px[0] = -100.0;
    cv::Mat irradiance;
    renderer.render_irradiance(exposure, irradiance);
    std::vector<double> mean(static_cast<std::size_t>(scene.width_px), 0.0);
    for (int y = scene.pointer_top_px; y < scene.pointer_bottom_px; ++y) {
      for (int x = 0; x < scene.width_px; ++x) mean[static_cast<std::size_t>(x)] += irradiance.at<float>(y, x);
    }
    for (double& m : mean) m /= scene.pointer_bottom_px - scene.pointer_top_px;
    return mean;
  };
  ground_ = band_mean(false);
  shape_ = band_mean(true);
  for (std::size_t x = 0; x < shape_.size(); ++x) shape_[x] /= ground_[x];
  noise_dn_ = std::sqrt(scene.read_noise_dn * scene.read_noise_dn + 1.0 / 12.0);  // read noise and 8-bit rounding
}

core::readout::LineBound SceneBound::at(double x_px, double gain, int half_window_px, Ticks ticks) const {
  const auto c = static_cast<std::size_t>(std::lround(x_px));
  core::readout::LineBoundScene s;
  s.polarity = core::readout::Polarity::dark;
  s.sigma_px = scene_.pointer_sigma_px;
  s.ground_dn = gain * ground_[c];
  s.slope_dn_per_px = gain * 0.5 * (ground_[c + 1] - ground_[c - 1]);
  s.contrast_dn = s.ground_dn * scene_.pointer_depth;
  s.noise_dn = noise_dn_;
  s.rows = scene_.pointer_bottom_px - scene_.pointer_top_px;
  s.centre_px = x_px;
  s.half_window_px = half_window_px;
  if (ticks == Ticks::masked) {
    s.masked_columns = masked_;
  } else if (ticks == Ticks::known) {
    s.ground_shape = [this](int column) { return shape_[static_cast<std::size_t>(column)]; };
  }
  return core::readout::line_position_bound(s);
}

}  // namespace gyrod::bench
