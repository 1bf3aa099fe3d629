// The learned background: learns only where the pointer is not, relates flickering
// frames to each other, and measures the profile's temporal noise.
#include "core/readout/learned_background.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace gyrod::core::readout {
namespace {

// A band whose columns carry a fixed pattern times a frame gain, plus noise.
cv::Mat band(double gain, double noise_dn, std::uint64_t seed, int pointer_column = -1) {
  cv::Mat m(10, 100, CV_8UC1);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_dn);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) {
      double v = gain * (150.0 + (x % 10 == 3 ? -60.0 : 0.0));  // "ticks" every 10 columns
      if (std::abs(x - pointer_column) <= 2) v *= 0.5;
      m.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(v + (noise_dn > 0.0 ? noise(rng) : 0.0));
    }
  }
  return m;
}

TEST(LearnedBackground, LearnsThePatternAwayFromThePointerAcrossFlicker) {
  LearnedBackground bg;
  bg.reserve(100);
  ColumnProfile profile;
  profile.reserve(100);
  for (int i = 0; i < 10; ++i) {
    const double gain = 1.0 + 0.05 * std::sin(i);  // flicker
    profile.compute(band(gain, 0.0, 1, 50), {0, 10}, {0, 100});
    (void)bg.learn(profile, {0, 100}, 50, 6);
  }
  EXPECT_TRUE(bg.ready({0, 40}));
  EXPECT_FALSE(bg.ready({40, 60}));  // under the pointer: never seen bare
  std::vector<double> shape(20);
  bg.shape({10, 30}, shape);
  // Ticks at 13 and 23: 90/150 of the ground, whatever the flicker was.
  EXPECT_NEAR(shape[3] / shape[0], 90.0 / 150.0, 0.01);
  EXPECT_NEAR(shape[13] / shape[1], 90.0 / 150.0, 0.01);
  double mean = 0.0;
  for (double s : shape) mean += s / 20.0;
  EXPECT_NEAR(mean, 1.0, 1e-12);
}

TEST(LearnedBackground, TemporalNoiseMatchesThePixelNoise) {
  LearnedBackground bg;
  bg.reserve(100);
  ColumnProfile profile;
  profile.reserve(100);
  double variance = NAN;
  double sum = 0.0;
  int n = 0;
  for (int i = 0; i < 60; ++i) {
    profile.compute(band(1.0, 4.0, 100 + static_cast<std::uint64_t>(i), 50), {0, 10}, {0, 100});
    variance = bg.learn(profile, {0, 100}, 50, 6);
    if (i >= 20 && std::isfinite(variance)) {
      sum += variance;
      ++n;
    }
  }
  ASSERT_GT(n, 30);
  // 4 DN per pixel averaged over 10 rows: 1.6 DN^2 per column (plus 1/12 for rounding).
  EXPECT_NEAR(sum / n, 16.0 / 10.0 + 1.0 / 120.0, 0.25);
}

TEST(LearnedBackground, AFrameWithoutOverlapIsNotLearnedAndForgetWorks) {
  LearnedBackground bg;
  bg.reserve(100);
  ColumnProfile profile;
  profile.reserve(100);
  profile.compute(band(1.0, 0.0, 1), {0, 10}, {0, 100});
  for (int i = 0; i < 8; ++i) (void)bg.learn(profile, {0, 40}, -100, 6);
  EXPECT_TRUE(bg.ready({0, 40}));
  // Columns 60..100 alone share nothing with what was learned: the gain is unknown.
  EXPECT_TRUE(std::isnan(bg.learn(profile, {60, 100}, -100, 6)));
  for (int i = 0; i < 8; ++i) (void)bg.learn(profile, {60, 100}, -100, 6);
  EXPECT_FALSE(bg.ready({60, 100}));
  bg.forget();
  EXPECT_FALSE(bg.ready({0, 40}));
}

}  // namespace
}  // namespace gyrod::core::readout
