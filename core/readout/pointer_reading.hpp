#pragma once
// What the readout says about one frame. Small and trivially copyable: returned by
// value or written into a caller-owned struct on the real-time path.
//
// Numbers that were not measured are NaN, never a guess: with a status other than ok,
// position_* and sigma_* are NaN; the confidence figures are filled as far as the
// readout got, to explain the status.

#include <cstdint>
#include <limits>

#include "core/readout/readout_config.hpp"
#include "core/readout/readout_status.hpp"

namespace gyrod::core::readout {

struct PointerReading {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  ReadoutStatus status = ReadoutStatus::no_pointer;
  ReadoutMode mode = ReadoutMode::none;
  std::uint32_t confidence_flags = 0;  ///< bits of readout::confidence, set whenever a check failed

  // The reading (status ok only).
  double position_px = kNaN;    ///< pointer centre, image column (sub-pixel)
  double position_incr = kNaN;  ///< on the gyro scale: sign (x - zero) / px_per_incr
  double sigma_px = kNaN;       ///< 1-sigma of position_px: fit covariance scaled by the residuals
  double sigma_incr = kNaN;

  // Confidence figures (NaN when the readout did not get that far).
  double match_score = kNaN;           ///< template correlation, -1..1 (1: exactly the pointer's shape)
  double contrast_dn = kNaN;           ///< fitted depth (dark) or height (bright) at the pointer's centre
  double width_px = kNaN;              ///< fitted Gaussian sigma of the pointer's cross-profile
  double fit_rms_dn = kNaN;            ///< residual RMS of the row-averaged profile
  double noise_dn = kNaN;              ///< noise per profile column that sigma_px assumes (pooled over recent frames)
  double ground_dn = kNaN;             ///< fitted ground level at the pointer
  double candidate_px = kNaN;          ///< where the search found a candidate (diagnostics only, also when rejected)
  int fit_columns = 0;                 ///< columns that entered the fit
  int masked_columns = 0;              ///< columns of the fit window left out (ticks, clipped)
  int iterations = 0;                  ///< Levenberg-Marquardt iterations
  FitGround ground = FitGround::none;  ///< what the fit took as the ground under the pointer

  // The scale and the ticks (NaN until measured; see tick_scale.hpp).
  ScaleMode scale_mode = ScaleMode::linear;  ///< how position_incr was converted in this frame
  double scale_sigma_incr = kNaN;  ///< systematic sigma of position_incr from the scale map (does not average down)
  double camera_shift_px = kNaN;   ///< the display's shift in the image since this measurement's first frames
  double camera_shift_sigma_px = kNaN;
  bool camera_moved = false;       ///< |camera_shift_px| above the threshold
  bool shift_compensated = false;  ///< position_incr follows camera_shift_px (ticks mode, or linear with compensate)

  [[nodiscard]] bool ok() const { return status == ReadoutStatus::ok; }
};

}  // namespace gyrod::core::readout
