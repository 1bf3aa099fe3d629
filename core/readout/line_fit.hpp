#pragma once
// Least-squares fit of the line-profile model (line_profile_model.hpp) to a row-averaged
// profile segment, with masked columns left out: the sub-pixel step of the paper's
// section 3.2.2, without its integer window. Levenberg-Marquardt on the five parameters,
// fixed-size normal equations (Eigen), no allocation, bounded iterations.
//
// Why not Eigen's unsupported LevenbergMarquardt: it works on dynamic-size matrices
// and allocates per call; this runs on every frame of the real-time path.

#include <cstdint>
#include <span>

#include "core/readout/line_profile_model.hpp"

namespace gyrod::core::readout {

/// Upper bound of the columns one fit may use (the window is a few pointer widths).
inline constexpr int kMaxFitColumns = 256;

struct LineFitRequest {
  std::span<const double> profile;    ///< row-mean grey values, profile[i] is column first_column + i
  std::span<const std::uint8_t> use;  ///< same length: 1 = fit this column, 0 = masked (tick, clipped)
  std::span<const double> shape;      ///< empty, or same length: known background shape beta(x) (dark)
  int first_column = 0;
  Polarity polarity = Polarity::dark;
  double centre_guess_px = 0.0;
  double sigma_guess_px = 1.5;
  int max_iterations = 30;
};

struct LineFitResult {
  bool converged = false;
  LineParams params;
  double x_ref = 0.0;         ///< reference column of the ground slope
  double centre_sd_px = 0.0;  ///< from the covariance, scaled by the residual variance
  double sigma_sd_px = 0.0;
  double centre_sd_unit_px = 0.0;  ///< the same for unit noise variance per column: sqrt((J^T J)^-1_cc)
  double residual_variance = 0.0;  ///< RSS / (columns - 5)
  double rms_dn = 0.0;             ///< residual RMS of the fitted profile
  double contrast_dn = 0.0;        ///< LineParams::contrast_dn
  int columns_used = 0;
  int iterations = 0;
};

/// Fits the model. Fails (converged = false) with fewer than 8 usable columns, a
/// singular system, or a centre leaving the segment; never throws.
[[nodiscard]] LineFitResult fit_line_profile(const LineFitRequest& request);

}  // namespace gyrod::core::readout
