#pragma once
// The static background of the pointer rows, learned per column: everything that does
// not move with the pointer (the scale's ticks, marks, dust, vignetting) as the row-
// averaged profile shows it where the pointer is not. The pointer moves over the
// scale, so over a swing every column it reaches is seen bare. The fit divides it out
// (beta(x) in line_profile_model.hpp), which removes ticks inside the pointer rows
// with their JPEG ringing, where masking them would lose a third of the columns.
//
// Each frame's illumination (flicker) is related to the background's by the ratio
// over the columns seen before; values are kept relative to the first learning frame.
// The scatter of those columns about the background is the profile's temporal noise.

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/readout/column_profile.hpp"
#include "core/readout/readout_config.hpp"

namespace gyrod::core::readout {

class LearnedBackground {
 public:
  static constexpr int kMinViews = 8;  ///< a column counts as known after this many views
  static constexpr int kMemory = 64;   ///< running mean over at most this many views

  /// Sizes the buffers for frames `width` columns wide and forgets everything.
  void reserve(int width);
  void forget();

  /// Every column of `window` known.
  [[nodiscard]] bool ready(PixelRange window) const;

  /// Learns from `profile` over `columns`, leaving out the columns within
  /// `exclusion_px` of `pointer_column` and clipped ones. Returns this frame's noise
  /// variance per profile column from the known columns (NaN if fewer than 4, or if
  /// the frame shares no column with what was learned and cannot be related to it).
  double learn(const ColumnProfile& profile, PixelRange columns, int pointer_column, int exclusion_px);

  /// beta(x) over `window` (must be ready), scaled to mean 1, into out[0..window.size()).
  void shape(PixelRange window, std::span<double> out) const;

 private:
  std::vector<double> value_;         // per column, at the first learning frame's illumination
  std::vector<std::uint16_t> views_;  // per column
  bool anything_ = false;
};

}  // namespace gyrod::core::readout
