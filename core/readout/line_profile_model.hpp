#pragma once
// The row-averaged grey-value profile of the pointer line across the columns: a line
// with a Gaussian cross-profile of width sigma, integrated over each pixel (what a
// sensor pixel sees), on a locally linear ground (illumination gradient, vignetting).
// The paper fits a Gaussian to the averaged profile (section 3.2.2); this is that
// Gaussian made exact for pixel sampling, plus the ground, so that the fit has no
// model error that depends on the fractional position (no peak locking).
//
//   dark pointer (it occludes the lit scale, so its depth scales with the light):
//     m(x) = (a + b u) beta(x) (1 - k g(x; c, s))
//   where beta(x) is the known shape of the static background (the scale's ticks as
//   learned from frames where the pointer was elsewhere; 1 where none is known),
//   bright light-mark on a dark ground (additive):
//     m(x) = a + b u + h g(x; c, s)
//   with u = x - x_ref and g the peak-1 Gaussian integrated over [x - 1/2, x + 1/2]:
//     g(x; c, s) = s sqrt(2 pi) [Phi((x + 1/2 - c) / s) - Phi((x - 1/2 - c) / s)]

#include <array>
#include <cstdint>
#include <span>

#include "core/gaussian_line.hpp"
#include "core/readout/readout_config.hpp"

namespace gyrod::core::readout {

/// Parameters of the profile model, in this order in the Jacobian's columns.
struct LineParams {
  static constexpr int kCount = 5;
  double ground = 0.0;     ///< a: ground level at x_ref, DN
  double slope = 0.0;      ///< b: ground slope, DN/px
  double strength = 0.0;   ///< k (dark: fraction of the ground taken away) or h (bright: peak height, DN)
  double centre_px = 0.0;  ///< c: line centre, image column
  double sigma_px = 1.0;   ///< s: Gaussian sigma

  /// Depth (dark) or height (bright) of the line at its centre, in DN.
  [[nodiscard]] double contrast_dn(Polarity polarity, double x_ref) const;
};

inline constexpr int kIndexGround = 0;
inline constexpr int kIndexSlope = 1;
inline constexpr int kIndexStrength = 2;
inline constexpr int kIndexCentre = 3;
inline constexpr int kIndexSigma = 4;

/// The pixel-integrated line profile the simulator draws (core/gaussian_line.hpp).
using core::pixel_integrated_line;

/// Evaluates the model and its Jacobian over `count` consecutive columns starting at
/// `first_column`. `shape` is beta(x) per column (dark polarity only; empty: 1).
/// Writes model values into `value[0..count)` and, if `jacobian` is not empty,
/// d value / d params into jacobian[i] (row i = column first_column + i).
/// No allocation; cost: count + 1 erfc and exp calls.
void evaluate_line_model(const LineParams& params, Polarity polarity, double x_ref, int first_column, int count,
                         std::span<const double> shape, std::span<double> value,
                         std::span<std::array<double, LineParams::kCount>> jacobian);

}  // namespace gyrod::core::readout
