#pragma once
// The per-frame pointer readout (NOTES.md, sections 3.1-3.2, done to the Cramér–Rao
// bound): one instance per camera, fed every frame of a measurement in order.
//
//   1. Row-band column profile over the pointer rows (column_profile.hpp).
//   2. Acquisition: template matching of the pointer's cross-profile over the usable
//      columns (line_search.hpp), tick columns masked when the rows show ticks
//      (tick_comb.hpp). Tracking: the same search in +-track_half_width_px around the
//      previous position; full-width re-acquisition when it fails.
//   3. Sub-pixel position: least-squares fit of the pixel-integrated Gaussian on a
//      linear ground (line_fit.hpp), sigma from its covariance and the residual
//      variance (pooled over recent frames, so that it does not scatter per frame).
//      The static background of the pointer rows (ticks, marks, dust: everything that
//      does not move with the pointer) is learned from the columns the pointer is not
//      on and divided out of the fit; until a window's columns are all learned, the
//      tick columns are masked instead.
//   4. Confidence checks; a frame that fails them yields a reason, never a number.
//   5. The tick scale (tick_scale.hpp): the ticks in every frame give the display's
//      shift and, in ticks mode, the map from the pointer's column to increments.
//
// Real-time: after the first frame (which sizes every buffer) process() allocates
// nothing and its work is bounded (at most one tracking attempt and one full search).

#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/fit/systematic_field.hpp"
#include "core/readout/column_profile.hpp"
#include "core/readout/learned_background.hpp"
#include "core/readout/line_fit.hpp"
#include "core/readout/line_search.hpp"
#include "core/readout/pointer_reading.hpp"
#include "core/readout/readout_config.hpp"
#include "core/readout/tick_comb.hpp"
#include "core/readout/tick_scale.hpp"

namespace gyrod::core::readout {

class PointerReadout {
 public:
  /// Validates `config` (InputError naming the TOML key).
  explicit PointerReadout(const ReadoutConfig& config);

  /// Reads one frame: CV_8UC1, any stride (a non-owning header over a driver buffer is
  /// fine). Never throws for a bad frame: the status says what is wrong.
  [[nodiscard]] PointerReading process(const cv::Mat& frame);
  void process(const cv::Mat& frame, PointerReading& out);

  /// Starts a new measurement: forgets tracking, the learned width, the camera-shift
  /// reference and the frame size.
  void reset();

  /// Forces the next frame to a full-width search (e.g. after a gap in the frames).
  void drop_track() { tracking_ = false; }

  [[nodiscard]] const ReadoutConfig& config() const { return config_; }
  [[nodiscard]] bool tracking() const { return tracking_; }
  [[nodiscard]] bool tick_masking_active() const { return masking_active_; }
  [[nodiscard]] double learned_sigma_px() const { return sigma_px_; }
  /// The ticks: their reference, the map and the display's shift (state off when the
  /// ticks are not watched).
  [[nodiscard]] const TickScale& tick_scale() const { return tick_scale_; }
  /// The tick rows in use (configured, or found in the measurement's first frame; empty: none).
  [[nodiscard]] PixelRange tick_rows() const { return tick_rows_; }
  /// The rows the pointer is read in: pointer.rows, less the rows at either end that the
  /// measurement's first reading showed without the pointer (a distorting eyepiece bends
  /// its ends into the configured rows), less a margin for the bend along the swing.
  [[nodiscard]] PixelRange pointer_rows() const { return config_.pointer_rows; }
  /// The systematic sigma (increments) of a position read at `position_incr`: the scale
  /// map's own uncertainty; 0 in linear mode (a fixed scale is exact by definition), NaN
  /// while the tick scale is not ready.
  [[nodiscard]] double scale_sigma_incr(double position_incr) const;
  /// The scale map's uncertainty as a field over position_incr (core/fit/systematic_field.hpp):
  /// its independent 1-sigma patterns tabulated between the reference's first and last
  /// ticks. Empty in linear mode or while the tick scale is not ready. Costs a few
  /// hundred inversions of the map: call it when scale_generation() changes.
  [[nodiscard]] fit::SystematicField scale_error_field() const;
  /// True while positions convert through the first frame's provisional tick map
  /// (TickScale::provisional): good for the live display, not for the fit.
  [[nodiscard]] bool scale_provisional() const { return ticks_convert() && tick_scale_.provisional(); }
  /// position_incr of a reading made earlier in this measurement (its position_px and
  /// camera_shift_px) through the tick map in use now: the provisional map's readings
  /// once the averaged map replaced it. NaN in linear mode or while the map is not ready.
  [[nodiscard]] double reconverted_incr(double position_px, double camera_shift_px) const;
  /// Changes whenever the tick map is rebuilt (its field changes with it).
  [[nodiscard]] int scale_generation() const { return tick_scale_.map_generation(); }

 private:
  bool check_frame(const cv::Mat& frame, PointerReading& out);
  void warm_up(int width, int height);
  bool track(const cv::Mat& frame, PointerReading& out);
  void acquire(const cv::Mat& frame, PointerReading& out);
  void rebuild_use(bool with_ticks, double tick_offset_px);
  void fit_candidate(const cv::Mat& frame, const LineCandidate& candidate, PointerReading& out);
  void fill_from_fit(const LineFitResult& fit, PointerReading& out);
  void judge(PointerReading& out, const LineFitResult& fit) const;
  void learn_width(double width_px);
  void resolve_tick_rows(const cv::Mat& frame);
  void update_ticks(const cv::Mat& frame, PointerReading& out);
  void convert(PointerReading& out) const;
  [[nodiscard]] double current_shift_px() const;
  [[nodiscard]] bool ticks_convert() const;
  void learn_background(double pointer_px);
  void forget_background();
  [[nodiscard]] bool learning_background() const;
  [[nodiscard]] int background_exclusion_px() const;
  void update_noise(FitGround ground, const LineFitResult& fit);
  [[nodiscard]] double noise_variance_for(FitGround ground, double residual_variance) const;
  [[nodiscard]] FitGround choose_ground(PixelRange window) const;
  /// Fills window_use_ (and window_shape_) for a fit in `window`; returns the share of clipped pixels.
  double prepare_window(const cv::Mat& frame, PixelRange window, FitGround ground);
  [[nodiscard]] int fit_half_width() const;
  bool fit_pointer_rows_to_pointer(const cv::Mat& frame, double pointer_px);

  ReadoutConfig config_;  // pointer_rows: those read in (see pointer_rows())
  PixelRange configured_pointer_rows_{};
  bool pointer_rows_checked_ = false;
  PixelRange valid_{};  // usable columns
  int width_ = 0;
  int height_ = 0;

  ColumnProfile profile_;
  PixelRange computed_{};               // columns of profile_ computed for this frame
  std::vector<std::uint8_t> base_use_;  // 1 inside the usable columns
  std::vector<std::uint8_t> use_;       // base_use_ without the tick columns
  std::vector<std::uint8_t> window_use_;
  LineSearch search_;
  TickComb comb_;

  double sigma_px_ = 1.5;  // learned pointer width
  bool tracking_ = false;
  double last_px_ = 0.0;
  bool masking_active_ = false;
  double tick_offset_px_ = 0.0;  // ticks at tick_offset_px_ + m pitch
  double mask_shift_px_ = 0.0;   // camera shift when the mask was built

  LearnedBackground background_;
  std::vector<double> window_shape_;
  double background_shift_px_ = 0.0;  // camera shift when learning started

  // Pooled residual variance per profile column (DN^2), per kind of ground.
  std::array<double, kFitGroundCount> noise_variance_{};
  std::array<int, kFitGroundCount> noise_frames_{};
  double temporal_variance_ = 0.0;  // scatter of the profile about the learned background (DN^2)
  int temporal_frames_ = 0;

  // Rows of the band without ticks (empty: none, or no ticks at all) and their profile.
  PixelRange free_rows_{};
  ColumnProfile free_profile_;
  std::vector<double> row_scratch_;

  TickScale tick_scale_;
  PixelRange tick_rows_{};
  std::vector<std::uint8_t> tick_usable_;  // per column: 0 where the pointer covers the tick rows
  std::int64_t frames_ = 0;
};

}  // namespace gyrod::core::readout
