#pragma once
// The tick-referenced scale: the ticks in every frame, not a constant, define where an
// increment is. Model of the tick rows over a measurement: a static shape (every
// tick's place and profile, learned from the first frames: distortion and graduation
// irregularities included) plus a rigid shift of the display in the camera's view that
// may step (a knock) or drift (a webcam on a clamp warming up), measured every frame.
//
//   1. Reference: the tick rows' column profiles in up to three row bands, with the
//      pointer's columns left out; the ticks found and numbered from the zero tick
//      (tick_finder.hpp), each fitted; the smooth display-to-image map fitted to their
//      means and tilts (tick_geometry.hpp): it says where label position j lies in the
//      pointer rows. Built from the measurement's first frame, so that it reads from
//      the start, and built again from the average of the first `reference_frames`
//      frames (less noise in every tick) unless the camera moved meanwhile.
//   2. Every frame: the display's shift by Gauss-Newton on all ticks at once against
//      their reference profiles (with a brightness gain for flicker): one number from
//      some forty lines, so that it adds little to the pointer's own noise. A shift that
//      the local search cannot follow (a jump) is found again by correlating the comb
//      with its reference within half a pitch.
//   3. The pointer's column converts to increments through the map at the pointer
//      rows, moved by the shift: u = sign * j.
// The config's [scale] is the labelling: zero_px says which tick is zero, sign the
// direction, px_per_incr the nominal pitch; both are checked against what is seen.
//
// Real-time: configure() sizes every buffer; update() allocates nothing; its work per
// frame is one profile of the tick rows and a few passes over the ticks' columns.

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/readout/column_profile.hpp"
#include "core/readout/line_profile_model.hpp"
#include "core/readout/readout_config.hpp"
#include "core/readout/tick_finder.hpp"
#include "core/readout/tick_geometry.hpp"

namespace gyrod::core::readout {

struct TickScaleSetup {
  ScaleConfig scale;          ///< labelling: zero tick, sign, nominal pitch
  PixelRange tick_rows{};     ///< rows where the ticks show
  PixelRange pointer_rows{};  ///< rows the pointer is read in (where the map is evaluated)
  Polarity polarity = Polarity::dark;
  int reference_frames = 25;  ///< frames averaged for the static shape
};

enum class TickScaleState : std::uint8_t {
  off,       ///< not configured
  learning,  ///< waiting for the first frame
  ready,     ///< the map and the shift are valid (refined once the first frames are averaged)
  failed,    ///< the reference showed no usable ticks (see reason())
};
[[nodiscard]] std::string_view name(TickScaleState state);

class TickScale {
 public:
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  /// Sizes the buffers for frames of this size (the only allocation) and starts learning.
  void configure(const TickScaleSetup& setup, int width, int height);
  /// A new measurement: learns the reference again; the shift restarts at zero.
  void reset();
  /// The rows the pointer is read in changed (PointerReadout::pointer_rows): where the map is evaluated.
  void set_pointer_rows(PixelRange rows) { setup_.pointer_rows = rows; }

  /// One frame (CV_8UC1, the caller checked its size). `usable` marks, per column, what
  /// may be used (0 for the pointer's columns when it crosses the tick rows; empty: all).
  void update(const cv::Mat& frame, std::span<const std::uint8_t> usable);

  [[nodiscard]] TickScaleState state() const { return state_; }
  [[nodiscard]] bool ready() const { return state_ == TickScaleState::ready && shift_valid_; }
  /// The map is the measurement's first frame's, to be replaced by the refined one once
  /// `reference_frames` frames are averaged: its error is common to every reading made
  /// through it, and the refined map's error patterns do not describe it.
  [[nodiscard]] bool provisional() const { return refining_; }
  /// The ticks seen contradict the configured pitch (failed): a reading through [scale]
  /// would be on another scale than the display's, so there is none (no linear fallback).
  [[nodiscard]] bool labelling_contradicted() const { return labelling_contradicted_; }
  /// Why the scale is not ready (empty when it is).
  [[nodiscard]] std::string_view reason() const;

  /// The display's shift in the image since the measurement's reference, px; NaN before.
  [[nodiscard]] double shift_px() const { return shift_valid_ ? shift_px_ + shift_offset_px_ : kNaN; }
  [[nodiscard]] double shift_sigma_px() const { return shift_valid_ ? shift_sigma_px_ : kNaN; }
  [[nodiscard]] int ticks_tracked() const { return ticks_in_shift_; }
  /// Residual RMS of the comb against its shifted reference in this frame, DN.
  [[nodiscard]] double comb_residual_dn() const { return residual_rms_dn_; }

  /// Label position j (increments along the image direction) of a pointer whose
  /// profile over the pointer rows is centred at column x_px in this frame; NaN if not ready.
  [[nodiscard]] double label_at(double x_px) const;
  /// The same through the current map for a pointer read earlier at x_px while the
  /// display's shift was `shift_px` (as shift_px() said then); NaN if not ready.
  [[nodiscard]] double label_at(double x_px, double shift_px) const;
  /// Image px per increment at label position j in the pointer rows.
  [[nodiscard]] double local_pitch_px(double j) const;
  /// Image px the pointer moves per px of shift at j (1 without distortion).
  [[nodiscard]] double shift_gain(double j) const;
  /// Systematic sigma (increments) of a reading at label position j: the map's own
  /// uncertainty, which does not average down over frames.
  [[nodiscard]] double map_sigma_incr(double j) const;
  /// The same as independent patterns over j (label_error_modes): the count written into
  /// `out`, 0 when not ready.
  int map_error_modes(double j, std::span<double> out) const;
  /// The map's own misfit at label position j: the smooth part of the ticks' residuals
  /// about the fitted map (averaged over 9 ticks, the white scatter's expected share
  /// removed; interpolated between ticks), in increments. What no parameter of the
  /// chosen model takes up: a pattern of the map's model error (0 when not ready).
  [[nodiscard]] double map_misfit_incr(double j) const;
  /// Counts the maps built (each reference): a new value means a new map and new modes.
  [[nodiscard]] int map_generation() const { return map_generation_; }
  /// The labels of the reference's first and last ticks (the map holds between them).
  [[nodiscard]] int first_label() const { return first_label_; }
  [[nodiscard]] int last_label() const { return last_label_; }

  [[nodiscard]] const TickGeometryFit& geometry_fit() const { return fit_; }
  /// The configured zero_px minus the zero tick's column in the tick rows as seen.
  [[nodiscard]] double zero_offset_px() const { return zero_offset_px_; }
  /// Seen pitch at the zero tick (tick rows) over the configured px_per_incr.
  [[nodiscard]] double pitch_ratio() const { return pitch_ratio_; }
  [[nodiscard]] int reference_ticks() const { return tick_count_; }

 private:
  struct TrackedTick {
    int label = 0;
    LineParams params;
    double x_ref = 0.0;
    int begin = 0;      ///< first column of its window
    int count = 0;      ///< columns in its window
    double gain = 1.0;  ///< image px per px of display shift
  };
  static constexpr int kMaxBands = 3;
  static constexpr int kMaxTicks = 160;
  static constexpr int kMaxWindow = 16;

  void learn(const cv::Mat& frame, std::span<const std::uint8_t> usable);
  void build_reference();
  bool fit_band(std::span<const double> profile, const LineParams& seed, int begin, int count,
                LineFitResult& out) const;
  bool gauss_newton(std::span<const std::uint8_t> usable, double& shift, double& gain, double& rss, int& columns,
                    double& shift_variance_unit);
  void track(const cv::Mat& frame, std::span<const std::uint8_t> usable);
  [[nodiscard]] double correlate_jump(std::span<const std::uint8_t> usable);

  TickScaleSetup setup_;
  int width_ = 0;
  int height_ = 0;
  TickScaleState state_ = TickScaleState::off;
  std::string_view reason_;

  // Reference accumulation: per band, per column, sum of the band means and a count.
  int bands_ = 1;
  std::array<PixelRange, kMaxBands> band_rows_{};
  std::array<std::vector<double>, kMaxBands> band_sum_;
  std::array<std::vector<double>, kMaxBands> band_mean_;
  std::vector<int> band_count_;
  std::vector<double> full_mean_;
  std::vector<std::uint8_t> reference_usable_;
  std::vector<double> scratch_;
  std::vector<double> reference_sharpness_;
  std::vector<double> sharpness_;
  int frames_learned_ = 0;
  bool labelling_contradicted_ = false;
  bool refining_ = false;              // averaging the first frames for the refined reference
  double learned_shift_sum_px_ = 0.0;  // their shifts against the first frame's reference

  ColumnProfile band_profile_;  // one band (learning) or the whole tick rows (tracking)
  std::array<FoundTick, kMaxTicks> found_{};
  std::array<TrackedTick, kMaxTicks> ticks_{};
  std::array<TrackedTick, kMaxTicks> saved_ticks_{};
  std::array<TickObservation, kMaxTicks * kMaxBands> observations_{};
  int tick_count_ = 0;
  TickGeometryFit fit_;
  int map_generation_ = 0;
  std::array<int, kMaxTicks> misfit_label_{};    // the used mean observations, by label ...
  std::array<double, kMaxTicks> misfit_incr_{};  // ... and their residual about the map
  int misfit_count_ = 0;
  int first_label_ = 0;
  int last_label_ = 0;
  double zero_offset_px_ = kNaN;
  double pitch_ratio_ = kNaN;

  // Tracking.
  bool shift_valid_ = false;
  double shift_px_ = 0.0;
  double shift_offset_px_ = 0.0;  // the current reference's shift against the first frame's
  double shift_sigma_px_ = kNaN;
  double gain_ = 1.0;
  double noise_variance_dn2_ = 0.0;  // pooled per-column residual variance of the comb
  int noise_frames_ = 0;
  double residual_rms_dn_ = kNaN;
  int ticks_in_shift_ = 0;
};

}  // namespace gyrod::core::readout
