// Template matching on the column profile: finds the pointer, not a sharp tick.
#include "core/readout/line_search.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/readout/line_profile_model.hpp"

namespace gyrod::core::readout {
namespace {

// Ground 190 DN with optional dark lines (centre, sigma, depth fraction).
struct Line {
  double centre;
  double sigma;
  double depth;
};

std::vector<double> profile_with(int width, const std::vector<Line>& lines, double ground = 190.0) {
  std::vector<double> p(static_cast<std::size_t>(width), ground);
  for (int x = 0; x < width; ++x) {
    double transmission = 1.0;
    for (const Line& l : lines) transmission *= 1.0 - l.depth * pixel_integrated_line(x, l.centre, l.sigma);
    p[static_cast<std::size_t>(x)] *= transmission;
  }
  return p;
}

TEST(LineSearch, FindsTheLineAndItsSubPixelCentre) {
  LineSearch search;
  search.set_template(1.5);
  const auto p = profile_with(640, {{312.3, 1.5, 0.5}});
  const std::vector<std::uint8_t> use(640, 1);
  const auto r = search.scan(p, use, {0, 640}, {0, 640}, Polarity::dark, 0.8);
  ASSERT_TRUE(r.best.found);
  EXPECT_EQ(r.best.column, 312);
  EXPECT_NEAR(r.best.centre_px, 312.3, 0.2);
  EXPECT_GT(r.best.score, 0.97);  // the template sits on the integer column, the line 0.3 px off
  EXPECT_NEAR(r.best.amplitude_dn, 0.5 * 190.0, 10.0);
  EXPECT_FALSE(r.second.found);
}

TEST(LineSearch, PrefersThePointerOverSharpTicks) {
  // Ticks every 15.625 px (sigma 0.45, as deep as the pointer) and one pointer.
  std::vector<Line> lines;
  for (double x = 8.0; x < 640.0; x += 15.625) lines.push_back({x, 0.45, 0.5});
  lines.push_back({401.7, 1.5, 0.5});
  const auto p = profile_with(640, lines);
  const std::vector<std::uint8_t> use(640, 1);
  LineSearch search;
  search.set_template(1.5);
  const auto r = search.scan(p, use, {0, 640}, {0, 640}, Polarity::dark, 0.5);
  ASSERT_TRUE(r.best.found);
  EXPECT_NEAR(r.best.centre_px, 401.7, 1.0);
  EXPECT_LT(r.second.amplitude_dn, 0.6 * r.best.amplitude_dn);
}

TEST(LineSearch, BrightPolarityAndPolaritySign) {
  std::vector<double> p(300, 5.0);
  for (int x = 0; x < 300; ++x) p[static_cast<std::size_t>(x)] += 120.0 * pixel_integrated_line(x, 150.6, 1.2);
  const std::vector<std::uint8_t> use(300, 1);
  LineSearch search;
  search.set_template(1.2);
  const auto bright = search.scan(p, use, {0, 300}, {0, 300}, Polarity::bright, 0.8);
  ASSERT_TRUE(bright.best.found);
  EXPECT_NEAR(bright.best.centre_px, 150.6, 0.3);
  // Read as a dark pointer, a bright line is no match.
  const auto dark = search.scan(p, use, {0, 300}, {0, 300}, Polarity::dark, 0.8);
  EXPECT_FALSE(dark.best.found);
}

TEST(LineSearch, ReportsASecondLineFarAway) {
  const auto p = profile_with(640, {{200.0, 1.5, 0.5}, {450.0, 1.5, 0.45}});
  const std::vector<std::uint8_t> use(640, 1);
  LineSearch search;
  search.set_template(1.5);
  const auto r = search.scan(p, use, {0, 640}, {0, 640}, Polarity::dark, 0.8);
  ASSERT_TRUE(r.best.found && r.second.found);
  EXPECT_EQ(r.best.column, 200);
  EXPECT_EQ(r.second.column, 450);
}

TEST(LineSearch, MaskedColumnsAndRangesAreRespected) {
  const auto p = profile_with(640, {{100.0, 1.5, 0.5}, {500.0, 1.5, 0.5}});
  std::vector<std::uint8_t> use(640, 1);
  LineSearch search;
  search.set_template(1.5);
  const auto right_half = search.scan(p, use, {0, 640}, {320, 640}, Polarity::dark, 0.8);
  ASSERT_TRUE(right_half.best.found);
  EXPECT_EQ(right_half.best.column, 500);
  std::fill(use.begin() + 490, use.begin() + 511, 0);
  const auto masked = search.scan(p, use, {0, 640}, {320, 640}, Polarity::dark, 0.8);
  EXPECT_FALSE(masked.best.found);
}

}  // namespace
}  // namespace gyrod::core::readout
