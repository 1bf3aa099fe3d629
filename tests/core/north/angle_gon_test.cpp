#include "core/north/angle_gon.hpp"

#include <gtest/gtest.h>

namespace gyrod::core::north {
namespace {

TEST(AngleGon, DirectionsLieInZeroTo400) {
  EXPECT_DOUBLE_EQ(normalize_direction_gon(401.5), 1.5);
  EXPECT_DOUBLE_EQ(normalize_direction_gon(-0.25), 399.75);
  EXPECT_DOUBLE_EQ(normalize_direction_gon(-800.0), 0.0);
  EXPECT_DOUBLE_EQ(normalize_direction_gon(400.0), 0.0);
  EXPECT_DOUBLE_EQ(normalize_direction_gon(123.456), 123.456);
  // The one value whose fmod rounds up to the full circle.
  EXPECT_EQ(normalize_direction_gon(-1e-17), 0.0);
}

TEST(AngleGon, DifferencesLieInMinus200To200) {
  EXPECT_NEAR(normalize_difference_gon(399.9 - 0.1), -0.2, 1e-12);
  EXPECT_NEAR(normalize_difference_gon(0.1 - 399.9), 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(normalize_difference_gon(200.0), 200.0);
  EXPECT_DOUBLE_EQ(normalize_difference_gon(-200.0), 200.0);
  EXPECT_DOUBLE_EQ(normalize_difference_gon(-150.0), -150.0);
  EXPECT_DOUBLE_EQ(normalize_difference_gon(250.0), -150.0);
}

}  // namespace
}  // namespace gyrod::core::north
