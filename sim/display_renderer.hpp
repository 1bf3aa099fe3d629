#pragma once
// Renders the gyro's scale display as the webcam sees it: illumination (vignetting,
// gradient, flicker), the scale (ticks at every increment, every 5th longer with
// digits), the pointer line with a Gaussian cross-profile integrated over each pixel
// and averaged over the exposure, optional defocus, shot and read noise, 8-bit
// quantisation and an optional JPEG round trip. Deterministic: the same scene and
// FrameExposure give the same image, bit for bit.

#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "codec/jpeg_codec.hpp"
#include "sim/scene_params.hpp"

namespace gyrod::sim {

/// What changes from frame to frame.
struct FrameExposure {
  static constexpr int kMaxSamples = 16;
  /// Pointer column in image pixels at evenly spaced instants across the exposure
  /// (already including any camera shift); the renderer averages the profiles.
  std::array<double, kMaxSamples> pointer_x_px{};
  int sample_count = 1;
  double display_shift_px = 0.0;   ///< where the scale (ticks, digits) sits in the image
  double illumination_gain = 1.0;  ///< flicker
  std::uint64_t noise_seed = 0;
};

class DisplayRenderer {
 public:
  /// Throws InputError naming the first inconsistent scene field.
  explicit DisplayRenderer(const SceneParams& scene);

  /// Renders into `out` (reallocated only if it is not CV_8UC1 of the scene's size).
  void render(const FrameExposure& exposure, cv::Mat& out);

  /// The light on the sensor before noise and quantisation (CV_32FC1, DN): what the
  /// 8-bit frame samples. For checking the renderer's geometry exactly.
  void render_irradiance(const FrameExposure& exposure, cv::Mat& out);

  [[nodiscard]] const SceneParams& scene() const { return scene_; }

 private:
  void update_scale_layers(double display_shift_px);
  void compute_pointer_profile(const FrameExposure& exposure);
  void prepare(const FrameExposure& exposure);
  void row_irradiance(int y, float* value);

  SceneParams scene_;
  double pointer_sigma_eff_px_;  // pointer width after defocus
  double pointer_peak_scale_;    // defocus spreads the line: peak drops as sigma/sigma_eff
  double tick_sigma_eff_px_;
  double tick_peak_scale_;

  std::vector<float> illumination_;   // width*height, relative, camera-fixed
  std::vector<float> row_all_ticks_;  // per row: weight of the rows where every tick is drawn
  std::vector<float> row_long_only_;  // per row: weight of the rows where only every 5th tick is
  std::vector<float> row_pointer_;    // per row: weight of the pointer rows
  std::array<float, 256> noise_sigma_by_level_{};

  // Scale layers, rebuilt only when the display shift changes.
  double layers_shift_px_ = 0.0;
  bool layers_valid_ = false;
  std::vector<float> ticks_all_;   // width: profile of all ticks
  std::vector<float> ticks_long_;  // width: profile of every 5th tick
  cv::Mat digits_base_;            // CV_32F coverage at zero shift
  cv::Mat digits_;                 // CV_32F coverage at layers_shift_px_
  int digit_rows_begin_ = 0;
  int digit_rows_end_ = 0;

  // Per-frame scratch, allocated once.
  float gain_ = 1.0F;
  std::vector<float> pointer_profile_;
  std::vector<float> noise_row_;
  std::vector<float> tick_row_;
  std::vector<float> value_row_;
  codec::JpegCodec jpeg_;  // the camera's JPEG round trip (scene_.jpeg_quality)
};

}  // namespace gyrod::sim
