#include "sim/scene_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/gaussian_line.hpp"

namespace gyrod::sim {

namespace {

// SplitMix64 (Steele, Lea, Flood 2014): a well-mixed 64-bit hash of (seed, k), so that a
// tick's error does not depend on which other ticks are drawn.
std::uint64_t mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// The radial factor 1 + k1 rho^2 + k2 rho^4 and the derivative of rho * factor.
double radial_factor(const LensDistortion& d, double rho2) {
  return 1.0 + rho2 * (d.k1 + d.k2 * rho2);
}
double radial_slope(const LensDistortion& d, double rho2) {
  return 1.0 + rho2 * (3.0 * d.k1 + 5.0 * d.k2 * rho2);
}

}  // namespace

double graduation_error_incr(const Graduation& graduation, int k) {
  if (graduation.error_incr == 0.0) {
    return 0.0;
  }
  const std::uint64_t h = mix(graduation.seed ^ mix(static_cast<std::uint64_t>(static_cast<std::int64_t>(k))));
  const double unit = static_cast<double>(h >> 11) * 0x1.0p-53;  // [0, 1)
  return graduation.error_incr * (2.0 * unit - 1.0);
}

SceneGeometry::SceneGeometry(const SceneParams& scene) : scene_(scene) {
  const auto& d = scene_.distortion;
  if (!(std::abs(d.k1) <= 1.0 && std::abs(d.k2) <= 1.0)) {
    throw InputError("simulated scene: distortion.k1 and distortion.k2 must be in [-1, 1]");
  }
  if (!(std::abs(scene_.camera_roll_rad) <= 0.2)) {
    throw InputError("simulated scene: camera_roll_rad must be in [-0.2, 0.2] (a small roll)");
  }
  centre_x_ = 0.5 * scene_.width_px;
  centre_y_ = 0.5 * scene_.height_px;
  cos_roll_ = std::cos(scene_.camera_roll_rad);
  sin_roll_ = std::sin(scene_.camera_roll_rad);
  distortion_x_ = centre_x_ + d.centre_dx_px;
  distortion_y_ = centre_y_ + d.centre_dy_px;
  inv_norm_ = 2.0 / std::hypot(scene_.width_px, scene_.height_px);
  pointer_mid_y_ = 0.5 * (scene_.pointer_top_px + scene_.pointer_bottom_px);
  warped_ = d.k1 != 0.0 || d.k2 != 0.0 || scene_.camera_roll_rad != 0.0;
  // The radial map must be monotone from the centre out to the ideal points of the
  // image's corners, or the image would fold over itself (strong barrel distortion about
  // a far off-centre point cannot reach the far corner).
  double rho_max = 0.0;
  for (const double x : {0.0, static_cast<double>(scene_.width_px)}) {
    for (const double y : {0.0, static_cast<double>(scene_.height_px)}) {
      rho_max = std::max(rho_max, std::hypot(x - distortion_x_, y - distortion_y_) * inv_norm_);
    }
  }
  const double step = rho_max / 400.0;
  for (double rho = 0.0; rho * radial_factor(d, rho * rho) < rho_max + step; rho += step) {
    if (radial_slope(d, rho * rho) < 0.05 || rho > 10.0 * rho_max) {
      throw InputError("simulated scene: distortion (k1 " + std::to_string(d.k1) + ", k2 " + std::to_string(d.k2) +
                       ") folds the image over itself before its far corner; use a smaller |k1|, |k2| or a centre "
                       "nearer the image centre");
    }
  }
}

double SceneGeometry::tick_display_x_px(int k) const {
  const auto& s = scene_.scale;
  return s.zero_px + s.sign * s.px_per_incr * (k + graduation_error_incr(scene_.graduation, k));
}

double SceneGeometry::display_x_px(double position_incr) const {
  const auto& s = scene_.scale;
  return s.zero_px + s.sign * s.px_per_incr * position_incr;
}

Point2 SceneGeometry::distort(Point2 ideal) const {
  const auto& d = scene_.distortion;
  const double dx = ideal.x - distortion_x_;
  const double dy = ideal.y - distortion_y_;
  const double rho2 = (dx * dx + dy * dy) * inv_norm_ * inv_norm_;
  const double f = radial_factor(d, rho2);
  return {distortion_x_ + dx * f, distortion_y_ + dy * f};
}

Point2 SceneGeometry::undistort(Point2 image) const {
  const auto& d = scene_.distortion;
  const double dx = image.x - distortion_x_;
  const double dy = image.y - distortion_y_;
  const double rho_d = std::hypot(dx, dy) * inv_norm_;
  if (rho_d == 0.0 || (d.k1 == 0.0 && d.k2 == 0.0)) {
    return image;
  }
  // Newton on rho * factor(rho^2) = rho_d; monotone (checked at construction).
  double rho = rho_d;
  for (int iteration = 0; iteration < 30; ++iteration) {
    const double rho2 = rho * rho;
    const double step = (rho * radial_factor(d, rho2) - rho_d) / radial_slope(d, rho2);
    rho -= step;
    if (std::abs(step) < 1e-15) {
      break;
    }
  }
  const double scale = rho / rho_d;
  return {distortion_x_ + dx * scale, distortion_y_ + dy * scale};
}

Point2 SceneGeometry::image_point(Point2 display, double shift_px) const {
  if (!warped_) {
    return {display.x + shift_px, display.y};
  }
  const double dx = display.x - centre_x_;
  const double dy = display.y - centre_y_;
  const Point2 ideal{centre_x_ + cos_roll_ * dx - sin_roll_ * dy + shift_px,
                     centre_y_ + sin_roll_ * dx + cos_roll_ * dy};
  return distort(ideal);
}

Point2 SceneGeometry::display_point(Point2 image, double shift_px) const {
  if (!warped_) {
    return {image.x - shift_px, image.y};
  }
  const Point2 ideal = undistort(image);
  const double dx = ideal.x - shift_px - centre_x_;
  const double dy = ideal.y - centre_y_;
  return {centre_x_ + cos_roll_ * dx + sin_roll_ * dy, centre_y_ - sin_roll_ * dx + cos_roll_ * dy};
}

double SceneGeometry::eyepiece_transmission(Point2 image) const {
  const auto& e = scene_.eyepiece;
  if (e.radius_px <= 0.0) {
    return 1.0;
  }
  const double r = std::hypot(image.x - (centre_x_ + e.centre_dx_px), image.y - (centre_y_ + e.centre_dy_px));
  const double rim = std::max(0.0, 1.0 - e.rim_vignetting * (r / e.radius_px) * (r / e.radius_px));
  return rim * core::normal_cdf((e.radius_px - r) / e.edge_sigma_px);
}

}  // namespace gyrod::sim
