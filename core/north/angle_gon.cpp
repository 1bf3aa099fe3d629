#include "core/north/angle_gon.hpp"

#include <cmath>

namespace gyrod::core::north {

double normalize_direction_gon(double x_gon) {
  double r = std::fmod(x_gon, kGonPerCircle);
  if (r < 0.0) r += kGonPerCircle;
  // -1e-17 + 400 rounds to 400.0: that direction is 0.
  return r >= kGonPerCircle ? 0.0 : r;
}

double normalize_difference_gon(double x_gon) {
  const double r = normalize_direction_gon(x_gon);
  return r > kGonPerCircle / 2.0 ? r - kGonPerCircle : r;
}

}  // namespace gyrod::core::north
