#pragma once
// Where the gyro scale's ticks and the pointer appear in the image: a smooth, monotone
// map from the display to image columns, fitted to the ticks (NOTES.md, section 3.1
// makes the scale linear and fixed; a real camera turns, looks through an eyepiece
// that distorts, and moves).
//
// The display is a plane with vertical lines: tick j (counted from the zero tick,
// growing to the right in the image) at display column X = x0 + pitch * j + roll * (Y - y_ref),
// the pointer at label position j likewise. The camera sees the plane through optics
// with radial distortion about (cx, cy):
//   x = cx + (X - cx) f,   y = cy + (Y - cy) f,   f = 1 + k1 rho^2 + k2 rho^4,
//   rho^2 = ((X - cx)^2 + (Y - cy)^2) / R^2,      R = half the image diagonal.
// A display that moves in the camera's view (a camera knocked or drifting) adds a
// common `shift` to X. The map is fitted with as few of these terms as the ticks call
// for (nested models, F-test), so that a plain camera keeps a plain linear scale.

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include <Eigen/Core>

#include "core/readout/readout_config.hpp"

namespace gyrod::core::readout {

enum class GeometryParam : std::uint8_t { x0, pitch, roll, cx, cy, k1, k2 };
inline constexpr int kGeometryParams = 7;
using GeometryVector = Eigen::Matrix<double, kGeometryParams, 1>;
using GeometryMatrix = Eigen::Matrix<double, kGeometryParams, kGeometryParams>;

/// The map's model, from the plainest up; each adds terms to the one before.
enum class GeometryModel : std::uint8_t {
  linear,   ///< x0, pitch: the fixed linear scale of the paper
  rotated,  ///< + roll: the camera turned about its axis (needs ticks seen at several rows)
  radial,   ///< + cx, cy, k1: radial distortion (an eyepiece, a wide-angle webcam lens)
  radial2,  ///< + k2
};
[[nodiscard]] std::string_view name(GeometryModel model);

class TickGeometry {
 public:
  TickGeometry() = default;
  /// `y_ref_px`: the row the roll turns about; `radius_px`: R of the distortion.
  TickGeometry(const GeometryVector& params, double y_ref_px, double radius_px);

  [[nodiscard]] const GeometryVector& params() const { return params_; }
  [[nodiscard]] double param(GeometryParam p) const { return params_[static_cast<int>(p)]; }
  [[nodiscard]] double y_ref_px() const { return y_ref_px_; }
  [[nodiscard]] double radius_px() const { return radius_px_; }

  /// Image column of the display line at label position j where it crosses image row y.
  [[nodiscard]] double column(double j, double y_px, double shift_px = 0.0) const;
  /// Mean image column of that line over the image rows [rows.begin, rows.end): what a
  /// column profile averaged over those rows sees (Simpson's rule; the line is smooth).
  [[nodiscard]] double band_column(double j, PixelRange rows, double shift_px = 0.0) const;
  /// Inverse of band_column in j (Newton); NaN if it does not converge.
  [[nodiscard]] double label_at(double x_px, PixelRange rows, double shift_px = 0.0) const;
  /// How many image px the line at j moves per px of display shift (1 without distortion).
  [[nodiscard]] double shift_gain(double j, PixelRange rows) const;
  /// d band_column / d j: the local pitch in image px per increment.
  [[nodiscard]] double local_pitch_px(double j, PixelRange rows) const;

 private:
  GeometryVector params_ = GeometryVector::Zero();
  double y_ref_px_ = 0.0;
  double radius_px_ = 400.0;
};

/// One measurement of a tick: its mean column over one row band (`kind` mean), or the
/// difference of its mean columns over two bands (`kind` tilt: how the line leans).
struct TickObservation {
  enum class Kind : std::uint8_t { mean, tilt };
  Kind kind = Kind::mean;
  int label = 0;  ///< j
  PixelRange rows{};
  PixelRange rows_b{};  ///< tilt: the second band (value = column over rows - column over rows_b)
  double value_px = 0.0;
  double sigma_px = 0.0;
  bool used = true;  ///< false: rejected as an outlier by the fit
};

struct TickGeometryFit {
  bool ok = false;
  GeometryModel model = GeometryModel::linear;
  TickGeometry geometry;
  /// Covariance of the parameters (zero rows/columns for those the model leaves out),
  /// each kind of observation's sigma widened in quadrature by its own residual scatter
  /// where that exceeds its stated sigma (graduation errors, JPEG: the ticks' real scatter).
  GeometryMatrix covariance = GeometryMatrix::Zero();
  double mean_residual_rms_px = 0.0;  ///< of the mean observations used
  double tilt_residual_rms_px = 0.0;
  double mean_scatter_ratio = 1.0;  ///< RMS of normalised residuals of the means (>1: scatter beyond the stated sigma)
  double tilt_scatter_ratio = 1.0;
  double mean_extra_sigma_px = 0.0;  ///< the means' scatter beyond their stated sigma, added in quadrature
  double tilt_extra_sigma_px = 0.0;
  int observations_used = 0;
  int observations_rejected = 0;
};

struct TickGeometryPriors {
  double width_px = 640.0;  ///< image size: the distortion centre's prior and R
  double height_px = 480.0;
  double y_ref_px = 0.0;
  double pitch_px = 15.625;  ///< nominal, the start value
  double x0_px = 320.0;      ///< start value of the zero tick's column
  GeometryModel max_model = GeometryModel::radial2;
};

/// Fits the map to the observations (weighted least squares, Levenberg-Marquardt,
/// outliers beyond 5 robust sigmas rejected), choosing the plainest model that the
/// next one does not beat significantly. Marks `used` in `observations`. Allocates
/// nothing; a few hundred observations cost well under a millisecond.
[[nodiscard]] TickGeometryFit fit_tick_geometry(std::span<TickObservation> observations,
                                                const TickGeometryPriors& priors);

/// The sigma of label_at(x, rows) due to the fit's covariance: what the scale map
/// itself contributes to a position read at label j (systematic: it does not average
/// down over frames).
[[nodiscard]] double label_sigma(const TickGeometryFit& fit, double j, PixelRange rows);

/// The same uncertainty as independent 1-sigma patterns over j: with C = L L^T (the fit's
/// covariance), mode m's error of a position read at label j is d label / d p . L_m, so
/// that the sum of their squares is label_sigma^2. Writes one value per mode into `out`
/// (as many as the fit has free parameters, at most out.size()) and returns the count;
/// 0 if the fit is not ok or j cannot be placed. Modes are the same functions of j for
/// every j of one fit: a reading's errors at two places are correlated through them.
int label_error_modes(const TickGeometryFit& fit, double j, PixelRange rows, std::span<double> out);

}  // namespace gyrod::core::readout
