#pragma once
// Cramér–Rao bound of the pointer position for a given scene: the smallest standard
// deviation any unbiased estimator can reach from one frame's row-averaged profile.
// For the line-profile model (line_profile_model.hpp) with white noise sigma_n per
// pixel averaged over N rows (sigma_col = sigma_n / sqrt(N) per column), the Fisher
// information is F = J^T J / sigma_col^2 over the columns in use; the bound is
// sqrt((F^-1)_cc).
//
// NOTES.md quotes the approximation for a Gaussian with everything but the centre
// known and an infinite window: sqrt(2 s / sqrt(pi)) sigma_col / D = 1.06 sqrt(s) sigma_col / D.

#include <functional>
#include <span>

#include "core/readout/readout_config.hpp"

namespace gyrod::core::readout {

struct LineBoundScene {
  Polarity polarity = Polarity::dark;
  double sigma_px = 1.2;                ///< the line's Gaussian sigma
  double contrast_dn = 100.0;           ///< dark: depth at the centre; bright: peak height (DN)
  double ground_dn = 200.0;             ///< ground level at the line (DN)
  double slope_dn_per_px = 0.0;         ///< ground gradient
  double noise_dn = 2.0;                ///< per-pixel noise sigma (add 1/12 DN^2 for 8-bit rounding if wanted)
  int rows = 90;                        ///< rows averaged
  double centre_px = 0.0;               ///< the bound depends slightly on the sub-pixel phase
  int half_window_px = 0;               ///< columns centre +- this; 0: ceil(8 sigma) (as good as infinite)
  std::span<const int> masked_columns;  ///< image columns left out (ticks)
  /// Known static background shape beta(column) multiplying the ground (ticks the fit
  /// divides out; dark polarity); empty: flat.
  std::function<double(int)> ground_shape;
};

struct LineBound {
  double full_px = 0.0;           ///< all five model parameters unknown, over the window
  double centre_only_px = 0.0;    ///< ground, contrast and width known
  double approximation_px = 0.0;  ///< NOTES.md: 1.06 sqrt(s) sigma_col / D
  int columns = 0;
};

/// Throws InputError for a scene without a bound (non-positive sigma, noise, rows or
/// contrast, or fewer usable columns than parameters).
[[nodiscard]] LineBound line_position_bound(const LineBoundScene& scene);

}  // namespace gyrod::core::readout
