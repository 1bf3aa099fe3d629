#pragma once
// The Gaussian line profile shared by the simulator (which renders the pointer) and the
// readout (which fits it): a line of peak 1 and width sigma, integrated over a pixel.
// One definition, so the model the readout fits is exactly the one the renderer draws.

#include <cmath>

namespace gyrod::core {

inline constexpr double kSqrt2Pi = 2.50662827463100050242;

/// Standard normal cumulative distribution function.
[[nodiscard]] inline double normal_cdf(double z) {
  return 0.5 * std::erfc(-z * 0.70710678118654752440);
}

/// Standard normal density.
[[nodiscard]] inline double normal_pdf(double z) {
  return 0.39894228040143267794 * std::exp(-0.5 * z * z);
}

/// exp(-(x - centre)^2 / (2 sigma^2)) integrated over the pixel [column - 1/2, column + 1/2].
[[nodiscard]] inline double pixel_integrated_line(double column, double centre_px, double sigma_px) {
  const double left = (column - 0.5 - centre_px) / sigma_px;
  const double right = (column + 0.5 - centre_px) / sigma_px;
  return sigma_px * kSqrt2Pi * (normal_cdf(right) - normal_cdf(left));
}

}  // namespace gyrod::core
