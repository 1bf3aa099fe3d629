#include "sim/pointer_profile.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/gaussian_line.hpp"

namespace gyrod::sim {

namespace {

using core::kSqrt2Pi;
using core::normal_cdf;
using core::normal_pdf;

void require_shape(bool condition, const std::string& message) {
  if (!condition) {
    throw InputError("simulated scene: pointer_shape." + message);
  }
}

// Integral of exp(-t^2 / 2 s^2) over [a, b].
double gaussian_integral(double a, double b, double sigma) {
  return sigma * kSqrt2Pi * (normal_cdf(b / sigma) - normal_cdf(a / sigma));
}

// Antiderivative of Phi: Psi(z) = z Phi(z) + phi(z).
double psi(double z) {
  return z * normal_cdf(z) + normal_pdf(z);
}

}  // namespace

PointerProfile::PointerProfile(const SceneParams& scene) : kind_(scene.pointer_shape.kind) {
  const auto& shape = scene.pointer_shape;
  const double d = scene.defocus_sigma_px;
  const double sigma = scene.pointer_sigma_px;
  sigma_left_px_ = std::hypot(sigma, d);
  sigma_right_px_ = sigma_left_px_;
  peak_scale_ = sigma / sigma_left_px_;
  bar_half_width_px_ = 0.5 * shape.bar_width_px;
  edge_sigma_px_ = std::hypot(shape.bar_edge_sigma_px, d);
  shadow_ratio_ = 0.0;
  shadow_offset_px_ = shape.shadow_offset_px;
  shadow_sigma_px_ = std::hypot(shape.shadow_sigma_px, d);
  switch (kind_) {
    case PointerKind::gaussian:
      reach_px_ = 7.0 * sigma_left_px_ + 1.0;
      break;
    case PointerKind::bar:
      require_shape(shape.bar_width_px >= 0.5 && shape.bar_width_px <= 50.0, "bar_width_px must be in [0.5, 50]");
      require_shape(shape.bar_edge_sigma_px > 0.05 && shape.bar_edge_sigma_px < 20.0,
                    "bar_edge_sigma_px must be in (0.05, 20)");
      peak_scale_ = 1.0;
      reach_px_ = bar_half_width_px_ + 7.0 * edge_sigma_px_ + 1.0;
      break;
    case PointerKind::shadowed: {
      const double right = shape.right_sigma_px > 0.0 ? shape.right_sigma_px : sigma;
      require_shape(shape.right_sigma_px >= 0.0 && shape.right_sigma_px < 50.0,
                    "right_sigma_px must be in [0, 50) (0: as pointer_sigma_px)");
      require_shape(shape.shadow_sigma_px > 0.05 && shape.shadow_sigma_px < 50.0,
                    "shadow_sigma_px must be in (0.05, 50)");
      require_shape(std::abs(shape.shadow_offset_px) < 50.0, "shadow_offset_px must be in (-50, 50)");
      require_shape(
          shape.shadow_depth >= 0.0 && scene.pointer_depth > 0.0 && scene.pointer_depth + shape.shadow_depth <= 1.0,
          "shadow_depth must be >= 0 with pointer_depth > 0 and pointer_depth + shadow_depth <= 1");
      sigma_right_px_ = std::hypot(right, d);
      // Each flank widened by the defocus, the peak lowered so that the area is kept.
      peak_scale_ = (sigma + right) / (sigma_left_px_ + sigma_right_px_);
      shadow_ratio_ = shape.shadow_depth / scene.pointer_depth * shape.shadow_sigma_px / shadow_sigma_px_;
      reach_px_ = std::max(7.0 * std::max(sigma_left_px_, sigma_right_px_),
                           std::abs(shadow_offset_px_) + 7.0 * shadow_sigma_px_) +
                  1.0;
      break;
    }
  }
}

double PointerProfile::mean_over(double a, double b) const {
  const double width = b - a;
  switch (kind_) {
    case PointerKind::gaussian:
      return peak_scale_ * gaussian_integral(a, b, sigma_left_px_) / width;
    case PointerKind::bar: {
      const double e = edge_sigma_px_;
      const double h = bar_half_width_px_;
      const double integral = e * ((psi((b + h) / e) - psi((a + h) / e)) - (psi((b - h) / e) - psi((a - h) / e)));
      return integral / width;
    }
    case PointerKind::shadowed: {
      double line = 0.0;
      if (a < 0.0) line += gaussian_integral(a, std::min(b, 0.0), sigma_left_px_);
      if (b > 0.0) line += gaussian_integral(std::max(a, 0.0), b, sigma_right_px_);
      const double shadow = gaussian_integral(a - shadow_offset_px_, b - shadow_offset_px_, shadow_sigma_px_);
      return (peak_scale_ * line + shadow_ratio_ * shadow) / width;
    }
  }
  return 0.0;
}

}  // namespace gyrod::sim
