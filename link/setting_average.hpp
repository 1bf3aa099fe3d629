#pragma once
// The mean of repeated circle readings at one setting (alpha_s, z) and its sigma, from
// the readings' spread and the instrument's spec: sigma^2 = sigma_spec^2 + s^2 / n.
// The spec's part is kept whole because repeating a reading on a clamped alidade does
// not average away the circle's own errors (graduation, eccentricity); the spread's part
// is what the repetition does reduce, and it grows honestly when the alidade moved.
// Directions are taken relative to the first reading, so a setting near 0/400 gon
// averages correctly.

#include <optional>
#include <span>

namespace gyrod::link {

struct SettingAverage {
  double mean_gon = 0.0;    ///< [0, 400)
  double sigma_gon = 0.0;   ///< of the mean
  double spread_gon = 0.0;  ///< sample standard deviation of one reading (0 for one reading)
  int count = 0;
};

/// Nullopt without readings. `spec_sigma_gon` >= 0.
[[nodiscard]] std::optional<SettingAverage> average_setting(std::span<const double> hz_gon, double spec_sigma_gon);

}  // namespace gyrod::link
