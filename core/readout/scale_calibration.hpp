#pragma once
// Scale calibration from one frame (NOTES.md, section 3.1: a fixed linear scale per
// measurement, p0 and p_i): finds the tick rows and the tick columns, fits
// x_k = zero_px + sign * px_per_incr * k robustly, and reports the residuals. Proposes
// the [scale] config for a new camera mount (gyroctl calibrate-scale).
//
// What the ticks cannot tell: the display draws a tick at every increment, every 5th
// longer with |k| above it. The pitch and the tick phase are measured; which long tick
// is zero comes from a hint (an approximate column, e.g. the current config), else
// from the labels (zero is the middle of the only run of three one-digit labels
// "5 0 5"), else the long tick nearest the image centre (flagged). The direction
// (sign) cannot be seen at all, since the labels are symmetric: it is taken from the
// caller (default +1: increments grow to the right).

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/readout/readout_config.hpp"

namespace gyrod::core::readout {

struct ScaleCalibrationOptions {
  PixelRange tick_rows{};              ///< rows where every tick shows; empty: found from the frame
  Polarity polarity = Polarity::dark;  ///< ticks share the pointer's polarity on the simulated display
  int sign = +1;                       ///< not observable from ticks or |k| labels
  std::optional<double> zero_hint_px;  ///< approximate column of scale zero (snapped to a long tick)
  double min_pitch_px = 4.0;
  double max_pitch_px = 0.0;  ///< 0: width / 8
};

struct TickMark {
  double x_px = 0.0;         ///< fitted centre
  double sd_px = 0.0;        ///< its standard deviation
  double width_px = 0.0;     ///< fitted Gaussian sigma
  int index = 0;             ///< tick number relative to the proposed zero
  double residual_px = 0.0;  ///< x_px minus the fitted scale
  int top_row = -1;          ///< topmost row of the tick's vertical line
  bool used = false;         ///< entered the final fit (not an outlier)
};

enum class ZeroSource { hint, labels, image_centre };

[[nodiscard]] std::string_view name(ZeroSource source);

struct ScaleCalibration {
  ScaleConfig scale;       ///< the proposed [scale] zero_px, px_per_incr, sign
  PixelRange tick_rows{};  ///< proposed scale.tick_rows (where the ticks were measured)
  double zero_sd_px = 0.0;
  double pitch_sd_px = 0.0;
  double residual_rms_px = 0.0;
  double residual_max_px = 0.0;
  int ticks_found = 0;
  int ticks_used = 0;
  double tick_sigma_px = 0.0;                 ///< median fitted tick width
  double suggested_mask_half_width_px = 0.0;  ///< for pointer.tick_mask_half_width_px
  bool long_ticks_found = false;              ///< every 5th tick told apart by its length
  ZeroSource zero_source = ZeroSource::image_centre;
  std::vector<TickMark> ticks;
  std::vector<std::string> notes;  ///< what the operator should check
};

/// Throws InputError if the frame is not CV_8UC1 or shows no tick comb.
[[nodiscard]] ScaleCalibration calibrate_scale(const cv::Mat& frame, const ScaleCalibrationOptions& options);

/// The rows showing a regular comb of sharp vertical lines (all ticks): the largest run
/// of 8-row blocks whose column profile is periodic, refined to rows. Empty if none.
/// `pitch_px` receives the comb's approximate pitch.
[[nodiscard]] PixelRange find_tick_rows(const cv::Mat& frame, double min_pitch_px, double max_pitch_px,
                                        double* pitch_px = nullptr);

}  // namespace gyrod::core::readout
