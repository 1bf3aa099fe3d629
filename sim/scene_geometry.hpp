#pragma once
// Where the simulated display's marks land in the image, and what light reaches it:
// the graduation (tick k with its printing error), the map from display coordinates to
// the image (camera roll and shift, then radial lens distortion) and its inverse, and
// the eyepiece circle's transmission.
//
// Coordinates, as everywhere in the simulator: x is a column with pixel centres at
// integers (zero_px, pointer columns, x_px in truth.csv); y is a row coordinate whose
// integers are pixel edges (row ranges [top, bottom)), so pixel row r has its centre at
// y = r + 0.5. The image centre is (width / 2, height / 2).
//
// Display -> image: p_ideal = c_image + R(roll) (p_display - c_image) + (shift, 0), then
// p_image = distort(p_ideal) (LensDistortion, scene_params.hpp). With no roll and no
// distortion the map is x_image = x_display + shift, y_image = y_display, exactly.

#include <cstdint>

#include "sim/scene_params.hpp"

namespace gyrod::sim {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

/// e_k of Graduation: uniform in [-error_incr, error_incr), a pure function of (seed, k).
[[nodiscard]] double graduation_error_incr(const Graduation& graduation, int k);

class SceneGeometry {
 public:
  /// Throws InputError naming a distortion that is not invertible over the image.
  explicit SceneGeometry(const SceneParams& scene);

  /// Whether the display -> image map is more than a horizontal shift (roll or distortion).
  [[nodiscard]] bool warped() const { return warped_; }

  /// Display column of tick k (with its graduation error).
  [[nodiscard]] double tick_display_x_px(int k) const;

  /// Display column of the scale reading u on the ideal scale (the truth's position).
  [[nodiscard]] double display_x_px(double position_incr) const;

  /// Image point of a display point for a camera shift.
  [[nodiscard]] Point2 image_point(Point2 display, double shift_px) const;

  /// Display point seen at an image point for a camera shift (inverse of image_point).
  [[nodiscard]] Point2 display_point(Point2 image, double shift_px) const;

  /// Ideal image point (before distortion) of a distorted one, and the map's forward direction.
  [[nodiscard]] Point2 undistort(Point2 image) const;
  [[nodiscard]] Point2 distort(Point2 ideal) const;

  /// Light the eyepiece lets through at an image point, 0..1 (1 without an eyepiece).
  [[nodiscard]] double eyepiece_transmission(Point2 image) const;

  /// Middle of the pointer rows in display coordinates: where truth.csv's x_px is taken.
  [[nodiscard]] double pointer_mid_row_y() const { return pointer_mid_y_; }

 private:
  SceneParams scene_;
  bool warped_ = false;
  double centre_x_ = 0.0;  // image centre: roll is about it
  double centre_y_ = 0.0;
  double cos_roll_ = 1.0;
  double sin_roll_ = 0.0;
  double distortion_x_ = 0.0;  // centre of distortion
  double distortion_y_ = 0.0;
  double inv_norm_ = 1.0;  // 1 / half diagonal
  double pointer_mid_y_ = 0.0;
};

}  // namespace gyrod::sim
