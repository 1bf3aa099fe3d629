#pragma once
// A simulated measurement: the frame schedule (rate, timestamp jitter, lost frames),
// the true pointer position of every frame, and its rendered image. Every frame is a
// pure function of (parameters, frame index): frames can be produced in any order and
// the same seed always gives the same measurement.

#include <cstdint>
#include <optional>

#include <opencv2/core/mat.hpp>

#include "sim/display_renderer.hpp"
#include "sim/scene_params.hpp"

namespace gyrod::sim {

struct SimulatedFrame {
  std::int64_t sequence = 0;        ///< nominal frame index; a lost frame leaves a gap
  double t_s = 0.0;                 ///< the frame's timestamp as a camera reports it: true_t_s + its error
  double true_t_s = 0.0;            ///< true mid-exposure time since the first frame
  double true_position_incr = 0.0;  ///< u(true_t_s)
  /// Image column of the pointer at mid-exposure (incl. camera shift); with roll or lens
  /// distortion, where its centre line crosses the middle row of the pointer rows.
  double true_pointer_x_px = 0.0;
  double display_shift_px = 0.0;  ///< camera shift at mid-exposure
};

class MeasurementSimulator {
 public:
  /// Throws InputError naming the first bad parameter.
  explicit MeasurementSimulator(const SimulationParams& params);

  [[nodiscard]] const SimulationParams& params() const { return params_; }

  /// Number of nominal frame slots in the duration (lost frames included).
  [[nodiscard]] std::int64_t nominal_frame_count() const { return nominal_frames_; }

  /// The frame in slot `sequence`, or nullopt if that frame is lost or out of range.
  [[nodiscard]] std::optional<SimulatedFrame> frame(std::int64_t sequence) const;

  /// The next frame that is not lost, in order; nullopt at the end of the measurement.
  [[nodiscard]] std::optional<SimulatedFrame> next();

  /// Renders `frame` into `out` (CV_8UC1, reused if already the right size).
  void render(const SimulatedFrame& frame, cv::Mat& out);

  /// Display column of the pointer for a scale reading u plus a camera shift (the image
  /// column when there is neither roll nor distortion; FrameExposure::pointer_x_px).
  [[nodiscard]] double pointer_column_px(double position_incr, double display_shift_px) const;

  /// SimulatedFrame::true_pointer_x_px for a scale reading u and a camera shift.
  [[nodiscard]] double true_pointer_image_x_px(double position_incr, double display_shift_px) const;

  /// The camera shift at time t (step, linear and thermal drift), px.
  [[nodiscard]] double display_shift_at(double t_s) const;

  [[nodiscard]] const SceneGeometry& geometry() const { return renderer_.geometry(); }

 private:
  SimulationParams params_;
  DisplayRenderer renderer_;
  std::int64_t nominal_frames_;
  std::int64_t next_sequence_ = 0;
};

}  // namespace gyrod::sim
