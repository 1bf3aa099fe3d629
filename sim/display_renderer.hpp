#pragma once
// Renders the gyro's scale display as the webcam sees it: illumination (vignetting,
// gradient, flicker, the eyepiece circle), the scale (ticks at every increment with their
// graduation error, every 5th longer with digits), the pointer line (Gaussian, bar or
// shadowed cross-profile, sim/pointer_profile.hpp) integrated over each pixel and
// averaged over the exposure, optional defocus, camera roll and lens distortion
// (sim/scene_geometry.hpp), shot and read noise, 8-bit quantisation and an optional JPEG
// round trip. Deterministic: the same scene and FrameExposure give the same image, bit
// for bit.
//
// Cost: what does not move is computed once. Without roll and distortion every row is
// built from 1-D column profiles (ticks, pointer) rebuilt only when they move. With them
// ("warped"), the display point of every pixel is computed once per renderer; the scale
// layer (ticks, digits) is rebuilt only when the camera shift changes, and the pointer
// is drawn per frame in its own columns only, from tabulated pixel-footprint profiles.

#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "codec/jpeg_codec.hpp"
#include "sim/pointer_profile.hpp"
#include "sim/scene_geometry.hpp"
#include "sim/scene_params.hpp"

namespace gyrod::sim {

/// What changes from frame to frame.
struct FrameExposure {
  static constexpr int kMaxSamples = 16;
  /// Pointer column on the display plus the camera shift at that instant (the column in
  /// the image when there is neither roll nor distortion), at evenly spaced instants
  /// across the exposure; the renderer averages the profiles.
  std::array<double, kMaxSamples> pointer_x_px{};
  int sample_count = 1;
  double display_shift_px = 0.0;   ///< camera shift at mid-exposure: moves the scale (ticks, digits)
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
  [[nodiscard]] const SceneGeometry& geometry() const { return geometry_; }

 private:
  // A profile tabulated against the display offset from its centre, one row per pixel
  // footprint width (warped scenes), linearly interpolated.
  struct FootprintTable {
    double reach_px = 0.0;
    double step_px = 1.0 / 128.0;
    int length = 0;  // samples per footprint
    double footprint_min = 1.0;
    double footprint_step = 0.02;
    int footprints = 1;
    std::vector<float> values;  // footprints x length

    [[nodiscard]] int footprint_index(double footprint) const;
    [[nodiscard]] float at(int footprint, double offset_px) const;
  };

  void update_scale_layers(double display_shift_px);
  void compute_pointer_profile(const FrameExposure& exposure);
  void prepare(const FrameExposure& exposure);
  void row_irradiance(int y, float* value);

  // Warped scenes (roll or distortion).
  void build_warp();
  void update_warped_layers(double display_shift_px);
  void prepare_warped_pointer(const FrameExposure& exposure);
  void warped_pointer_row(int y, float* coverage, int& first, int& last) const;
  void row_irradiance_warped(int y, float* value);

  SceneParams scene_;
  SceneGeometry geometry_;
  PointerProfile pointer_shape_;
  bool warped_ = false;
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
  std::vector<double> tick_x_;  // display column of tick k_first_ + i (graduation error included)
  int k_first_ = 0;

  // Warped scenes: per pixel (width * height), computed once.
  std::vector<float> display_dx_;             // display x minus the pixel's column, at zero shift
  std::vector<float> display_y_;              // display y at zero shift
  std::vector<float> footprint_x_;            // display px per image px along a row (for the vertical lines)
  std::vector<std::uint8_t> tick_footprint_;  // its index into tick_table_
  std::vector<float> row_footprint_y_;        // display rows per image row, per pixel
  std::vector<float> row_display_y_min_;      // per image row: its pixels' display rows at zero shift
  std::vector<float> row_display_y_max_;
  std::vector<std::uint8_t> row_has_content_;  // the scale layer of this row is not bare
  FootprintTable tick_table_;
  FootprintTable pointer_table_;
  // ... and per camera shift.
  std::vector<float> scale_content_;   // 1 = bare scale; ticks and digits take away
  std::vector<float> pointer_weight_;  // pointer rows' weight per pixel (rows [pointer_rows_begin_, end))
  int pointer_rows_begin_ = 0;
  int pointer_rows_end_ = 0;
  double cos_roll_ = 1.0;
  double sin_roll_ = 0.0;
  // Per frame: the pointer's display column at mid-exposure and its smear (the exposure's
  // linear motion widens every pixel's footprint: a box of the same variance).
  double pointer_display_x_ = 0.0;
  double pointer_smear_px_ = 0.0;
  double pointer_smear_lo_px_ = 0.0;
  double pointer_smear_hi_px_ = 0.0;
  std::vector<float> pointer_row_;  // coverage in the current row's pointer columns
  codec::JpegCodec jpeg_;           // the camera's JPEG round trip (scene_.jpeg_quality)
};

}  // namespace gyrod::sim
