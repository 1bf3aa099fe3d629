// The Cramér–Rao bound against its closed form and its expected scalings.
#include "core/readout/line_position_bound.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace gyrod::core::readout {
namespace {

TEST(LinePositionBound, CentreOnlyBoundMatchesTheClosedFormForWideLines) {
  // For a line much wider than a pixel, pixel integration hardly matters and the
  // centre-only bound is sqrt(2 s / sqrt(pi)) sigma_col / D (NOTES.md).
  LineBoundScene s;
  s.sigma_px = 4.0;
  s.contrast_dn = 100.0;
  s.noise_dn = 2.0;
  s.rows = 90;
  s.centre_px = 300.0;
  const auto b = line_position_bound(s);
  EXPECT_NEAR(b.centre_only_px / b.approximation_px, 1.0, 0.01);
  EXPECT_GE(b.full_px, b.centre_only_px);
}

TEST(LinePositionBound, NotesFigureForThePapersGeometry) {
  // NOTES.md: D = 100 DN, 2 DN over 90 rows, s = 1.2 px: about 0.0026 px.
  LineBoundScene s;
  s.centre_px = 320.0;
  const auto b = line_position_bound(s);
  EXPECT_NEAR(b.approximation_px, 0.0026, 0.0002);
  EXPECT_NEAR(b.centre_only_px, 0.0026, 0.0003);
}

TEST(LinePositionBound, ScalesWithNoiseRowsAndContrast) {
  LineBoundScene s;
  s.centre_px = 320.3;
  const double base = line_position_bound(s).full_px;
  s.noise_dn *= 2.0;
  EXPECT_NEAR(line_position_bound(s).full_px / base, 2.0, 1e-9);
  s.noise_dn /= 2.0;
  s.rows *= 4;
  EXPECT_NEAR(line_position_bound(s).full_px / base, 0.5, 1e-9);
  s.rows /= 4;
  s.contrast_dn *= 0.5;  // the ground stays: strength halves
  EXPECT_NEAR(line_position_bound(s).full_px / base, 2.0, 0.05);
}

TEST(LinePositionBound, MaskingTheCentreCostsPrecision) {
  LineBoundScene s;
  s.sigma_px = 1.5;
  s.centre_px = 200.0;
  const double open = line_position_bound(s).full_px;
  const std::vector<int> masked{199, 200, 201};
  s.masked_columns = masked;
  const auto b = line_position_bound(s);
  EXPECT_GT(b.full_px, 1.3 * open);
  EXPECT_EQ(b.columns, 2 * static_cast<int>(std::ceil(8 * 1.5)) + 1 - 3);
}

TEST(LinePositionBound, RejectsScenesWithoutABound) {
  LineBoundScene s;
  s.noise_dn = 0.0;
  EXPECT_THROW((void)line_position_bound(s), InputError);
  s = LineBoundScene{};
  s.half_window_px = 2;  // 5 columns, 5 parameters
  EXPECT_THROW((void)line_position_bound(s), InputError);
}

}  // namespace
}  // namespace gyrod::core::readout
