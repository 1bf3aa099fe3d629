#pragma once
// Angles on the total station's circle in gon (400 gon per full circle). Directions
// (alpha_K, W, azimuth, grid bearing) live in [0, 400); differences of directions
// (alpha_s1 - alpha_s2, the instrument constant E, the meridian convergence) live in
// (-200, 200], so that 399.9 and 0.1 gon are 0.2 gon apart, not 399.8.

namespace gyrod::core::north {

inline constexpr double kGonPerCircle = 400.0;
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kRadPerGon = kPi / 200.0;
inline constexpr double kRadPerDeg = kPi / 180.0;

/// x reduced to [0, 400) gon.
[[nodiscard]] double normalize_direction_gon(double x_gon);

/// x reduced to (-200, 200] gon.
[[nodiscard]] double normalize_difference_gon(double x_gon);

}  // namespace gyrod::core::north
