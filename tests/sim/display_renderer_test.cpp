// The renderer checked against its own truth: sub-pixel placement, polarity, ticks,
// noise, defocus, flicker, JPEG, frame sizes and parameter validation.
#include "sim/display_renderer.hpp"

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/error.hpp"
#include "core/gaussian_line.hpp"

namespace gyrod::sim {
namespace {

// A scene with nothing but the pointer on a perfectly flat ground.
SceneParams bare_scene() {
  SceneParams s;
  s.vignetting = 0.0;
  s.gradient = 0.0;
  s.tick_depth = 0.0;
  s.digits = false;
  s.read_noise_dn = 0.0;
  return s;
}

FrameExposure still_pointer(double x_px, std::uint64_t seed = 7) {
  FrameExposure e;
  e.pointer_x_px[0] = x_px;
  e.sample_count = 1;
  e.noise_seed = seed;
  return e;
}

// Darkness-weighted centroid of the pointer rows over columns [x0 - half, x0 + half].
template <typename Pixel>
double darkness_centroid(const cv::Mat& image, const SceneParams& s, double x0, int half) {
  double weight_sum = 0.0;
  double moment = 0.0;
  for (int y = s.pointer_top_px; y < s.pointer_bottom_px; ++y) {
    for (int x = static_cast<int>(x0) - half; x <= static_cast<int>(x0) + half; ++x) {
      const double darkness = s.white_dn - image.at<Pixel>(y, x);
      weight_sum += darkness;
      moment += darkness * x;
    }
  }
  return moment / weight_sum;
}

double darkness_centroid(const cv::Mat& image, const SceneParams& s, double x0, int half) {
  return image.type() == CV_32FC1 ? darkness_centroid<float>(image, s, x0, half)
                                  : darkness_centroid<std::uint8_t>(image, s, x0, half);
}

double row_mean(const cv::Mat& image, int y, int x0, int x1) {
  double sum = 0.0;
  for (int x = x0; x < x1; ++x) sum += image.at<std::uint8_t>(y, x);
  return sum / (x1 - x0);
}

// The renderer's geometry, before the sensor: noise-free, flat ground, no ticks.
TEST(DisplayRenderer, PointerCentroidMatchesTruthAcrossSubPixelOffsets) {
  const SceneParams s = bare_scene();
  DisplayRenderer renderer(s);
  cv::Mat light;
  double worst = 0.0;
  for (int i = 0; i < 40; ++i) {
    const double x = 300.0 + i * 0.025 + 0.0123;
    renderer.render_irradiance(still_pointer(x), light);
    worst = std::max(worst, std::abs(darkness_centroid(light, s, x, 12) - x));
  }
  EXPECT_LE(worst, 0.0005) << "worst centroid error over sub-pixel offsets, px";
}

// The 8-bit frames: noise-free, every row quantises alike, so the quantisation error
// (+-0.5 DN per pixel) does not average out over the rows. Its effect on the centroid
// is sqrt(sum (x - c)^2 / 12) / (line area) ~ 0.004 px rms for a 100 DN deep line; the
// bound here is 3x that. Averaged over frames with 2 DN read noise (which dithers the
// quantisation), the 8-bit centroid reaches the truth to <= 0.005 px.
TEST(DisplayRenderer, EightBitCentroidIsLimitedOnlyByQuantisation) {
  SceneParams s = bare_scene();
  DisplayRenderer renderer(s);
  cv::Mat image;
  double worst = 0.0;
  for (int i = 0; i < 20; ++i) {
    const double x = 250.0 + i * 0.05;
    renderer.render(still_pointer(x), image);
    worst = std::max(worst, std::abs(darkness_centroid(image, s, x, 12) - x));
  }
  EXPECT_LE(worst, 0.015);

  s.read_noise_dn = 2.0;
  DisplayRenderer noisy(s);
  double worst_mean = 0.0;
  for (int i = 0; i < 10; ++i) {
    const double x = 250.0 + i * 0.1 + 0.03;
    double sum = 0.0;
    constexpr int kFrames = 30;
    for (int f = 0; f < kFrames; ++f) {
      noisy.render(still_pointer(x, 1000 + f), image);
      sum += darkness_centroid(image, s, x, 8);
    }
    worst_mean = std::max(worst_mean, std::abs(sum / kFrames - x));
  }
  EXPECT_LE(worst_mean, 0.005);
}

TEST(DisplayRenderer, ExposureAveragesTheMovingProfile) {
  SceneParams s = bare_scene();
  s.white_dn = 250.0;
  s.pointer_depth = 0.8;
  DisplayRenderer renderer(s);
  FrameExposure moving;
  moving.sample_count = 16;
  for (int i = 0; i < 16; ++i) moving.pointer_x_px[i] = 300.0 + 0.2 * i;  // 3 px smear
  cv::Mat image;
  renderer.render(moving, image);
  EXPECT_NEAR(darkness_centroid(image, s, 301.5, 14), 301.5, 0.005);
  // The smear widens the profile: fewer dark DN at the centre than a still pointer.
  cv::Mat still;
  renderer.render(still_pointer(301.5), still);
  const int y = s.pointer_top_px + 40;
  EXPECT_GT(image.at<std::uint8_t>(y, 301), still.at<std::uint8_t>(y, 301) + 10);
}

TEST(DisplayRenderer, PointerDepthAndRows) {
  const SceneParams s = bare_scene();
  DisplayRenderer renderer(s);
  cv::Mat image;
  renderer.render(still_pointer(320.0), image);
  const int inside = s.pointer_top_px + 10;
  // Centre pixel: 200 DN ground minus 0.5 * 200 * (pixel-integrated peak of sigma 1.2).
  const double expected = 200.0 * (1.0 - 0.5 * core::pixel_integrated_line(320, 320.0, 1.2));
  EXPECT_NEAR(image.at<std::uint8_t>(inside, 320), expected, 0.51);
  EXPECT_EQ(image.at<std::uint8_t>(s.pointer_top_px - 1, 320), 200);
  EXPECT_EQ(image.at<std::uint8_t>(s.pointer_bottom_px, 320), 200);
  EXPECT_EQ(image.at<std::uint8_t>(inside, 340), 200);
}

TEST(DisplayRenderer, PixelIntegratedLineIntegratesToTheLineArea) {
  double total = 0.0;
  for (int x = 280; x <= 360; ++x) total += core::pixel_integrated_line(x, 320.37, 1.2);
  EXPECT_NEAR(total, 1.2 * std::sqrt(2.0 * M_PI), 1e-9);
}

TEST(DisplayRenderer, BrightPolarityInvertsTheDisplay) {
  SceneParams s = bare_scene();
  s.polarity = Polarity::bright_on_dark;
  s.black_dn = 20.0;
  DisplayRenderer renderer(s);
  cv::Mat image;
  renderer.render(still_pointer(320.0), image);
  const int y = s.pointer_top_px + 10;
  EXPECT_EQ(image.at<std::uint8_t>(y, 360), 20);   // dark ground
  EXPECT_GT(image.at<std::uint8_t>(y, 320), 100);  // bright light-mark
}

TEST(DisplayRenderer, TicksAtEveryIncrementLongerEveryFifth) {
  SceneParams s = bare_scene();
  s.tick_depth = 0.6;
  DisplayRenderer renderer(s);
  cv::Mat image;
  renderer.render(still_pointer(-100.0), image);  // pointer out of view
  const int short_row = (s.short_tick_top_px + s.tick_bottom_px) / 2;
  const int long_only_row = (s.long_tick_top_px + s.short_tick_top_px) / 2;
  const auto tick_col = [&](int k) { return static_cast<int>(std::lround(s.scale.zero_px + s.scale.px_per_incr * k)); };
  for (int k = -5; k <= 5; ++k) {
    EXPECT_LT(image.at<std::uint8_t>(short_row, tick_col(k)), 150) << "tick " << k;
    const bool long_tick = k % 5 == 0;
    EXPECT_EQ(image.at<std::uint8_t>(long_only_row, tick_col(k)) < 150, long_tick) << "tick " << k;
  }
  // Between ticks the ground is untouched.
  EXPECT_EQ(image.at<std::uint8_t>(short_row, tick_col(1) + 7), 200);
}

TEST(DisplayRenderer, DigitsAboveTheLongTicks) {
  SceneParams s = bare_scene();
  s.tick_depth = 0.6;
  s.digits = true;
  DisplayRenderer renderer(s);
  cv::Mat image;
  renderer.render(still_pointer(-100.0), image);
  const cv::Mat band = image.rowRange(s.digit_top_px, s.digit_top_px + s.digit_height_px);
  double min_value = 0.0;
  cv::minMaxLoc(band, &min_value);
  EXPECT_LT(min_value, 150.0) << "digits leave ink in the digit rows";
  s.digits = false;
  DisplayRenderer without(s);
  without.render(still_pointer(-100.0), image);
  cv::minMaxLoc(image.rowRange(s.digit_top_px, s.digit_top_px + s.digit_height_px), &min_value);
  EXPECT_EQ(min_value, 200.0);
}

TEST(DisplayRenderer, VignettingAndGradientShapeTheGround) {
  SceneParams s = bare_scene();
  s.vignetting = 0.3;
  s.gradient = 0.1;
  DisplayRenderer renderer(s);
  cv::Mat image;
  renderer.render(still_pointer(-100.0), image);
  const double centre = image.at<std::uint8_t>(240, 320);
  EXPECT_NEAR(centre, 200.0, 1.0);
  EXPECT_LT(image.at<std::uint8_t>(2, 2), centre * 0.8);                    // dark corner
  EXPECT_GT(row_mean(image, 240, 600, 630), row_mean(image, 240, 10, 40));  // gradient to the right
}

TEST(DisplayRenderer, ReadNoiseHasTheConfiguredSigma) {
  SceneParams s = bare_scene();
  s.read_noise_dn = 2.0;
  DisplayRenderer renderer(s);
  cv::Mat a;
  cv::Mat b;
  renderer.render(still_pointer(-100.0, 1), a);
  renderer.render(still_pointer(-100.0, 2), b);
  cv::Mat diff;
  cv::subtract(a, b, diff, cv::noArray(), CV_32F);
  cv::Scalar mean;
  cv::Scalar sd;
  cv::meanStdDev(diff, mean, sd);
  // Quantisation adds 1/12 DN^2 per image.
  EXPECT_NEAR(sd[0] / std::sqrt(2.0), std::sqrt(4.0 + 1.0 / 12.0), 0.05);
  EXPECT_NEAR(mean[0], 0.0, 0.02);
}

TEST(DisplayRenderer, ShotNoiseGrowsWithTheSignal) {
  SceneParams s = bare_scene();
  s.read_noise_dn = 0.5;
  s.electrons_per_dn = 4.0;  // 200 DN ground: sqrt(0.25 + 50) = 7.1 DN
  DisplayRenderer renderer(s);
  cv::Mat a;
  cv::Mat b;
  renderer.render(still_pointer(-100.0, 1), a);
  renderer.render(still_pointer(-100.0, 2), b);
  cv::Mat diff;
  cv::subtract(a, b, diff, cv::noArray(), CV_32F);
  cv::Scalar mean;
  cv::Scalar sd;
  cv::meanStdDev(diff, mean, sd);
  EXPECT_NEAR(sd[0] / std::sqrt(2.0), std::sqrt(0.25 + 50.0 + 1.0 / 12.0), 0.2);
}

TEST(DisplayRenderer, SameSeedSameImageOtherSeedOtherNoise) {
  const SceneParams s;  // full default scene, noisy
  DisplayRenderer one(s);
  DisplayRenderer two(s);
  cv::Mat a;
  cv::Mat b;
  cv::Mat c;
  one.render(still_pointer(321.3, 99), a);
  two.render(still_pointer(321.3, 99), b);
  one.render(still_pointer(321.3, 100), c);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 1000.0);
}

TEST(DisplayRenderer, DefocusWidensThePointerKeepingItsArea) {
  SceneParams s = bare_scene();
  s.white_dn = 250.0;
  s.pointer_depth = 0.8;
  DisplayRenderer sharp(s);
  s.defocus_sigma_px = 1.6;
  DisplayRenderer blurred(s);
  cv::Mat a;
  cv::Mat b;
  sharp.render(still_pointer(320.3), a);
  blurred.render(still_pointer(320.3), b);
  const int y = s.pointer_top_px + 45;
  auto moments = [&](const cv::Mat& m) {
    double area = 0.0;
    double second = 0.0;
    for (int x = 300; x <= 340; ++x) {
      const double dark = 250.0 - m.at<std::uint8_t>(y, x);
      area += dark;
      second += dark * (x - 320.3) * (x - 320.3);
    }
    return std::pair{area, std::sqrt(second / area)};
  };
  const auto [area_sharp, width_sharp] = moments(a);
  const auto [area_blur, width_blur] = moments(b);
  EXPECT_NEAR(area_blur / area_sharp, 1.0, 0.02);
  // sigma 1.2 -> hypot(1.2, 1.6) = 2.0; the pixel box adds 1/12 px^2 to both.
  EXPECT_NEAR(width_sharp, std::sqrt(1.44 + 1.0 / 12.0), 0.03);
  EXPECT_NEAR(width_blur, std::sqrt(4.0 + 1.0 / 12.0), 0.05);
}

TEST(DisplayRenderer, FlickerScalesTheBrightness) {
  const SceneParams s = bare_scene();
  DisplayRenderer renderer(s);
  FrameExposure e = still_pointer(-100.0);
  e.illumination_gain = 1.02;
  cv::Mat image;
  renderer.render(e, image);
  EXPECT_NEAR(row_mean(image, 10, 0, 640), 204.0, 0.01);
}

TEST(DisplayRenderer, JpegRoundTripChangesPixelsButKeepsTheScene) {
  SceneParams s;
  DisplayRenderer plain(s);
  s.jpeg_quality = 75;
  DisplayRenderer jpeg(s);
  cv::Mat a;
  cv::Mat b;
  plain.render(still_pointer(321.3), a);
  jpeg.render(still_pointer(321.3), b);
  ASSERT_EQ(b.type(), CV_8UC1);
  ASSERT_EQ(b.size(), a.size());
  const double rms = cv::norm(a, b, cv::NORM_L2) / std::sqrt(static_cast<double>(a.total()));
  EXPECT_GT(rms, 0.3);
  EXPECT_LT(rms, 4.0);
}

TEST(DisplayRenderer, DisplayShiftMovesTicksAndDigits) {
  SceneParams s = bare_scene();
  s.tick_depth = 0.6;
  s.digits = true;
  DisplayRenderer renderer(s);
  cv::Mat a;
  cv::Mat b;
  renderer.render(still_pointer(-100.0), a);
  FrameExposure shifted = still_pointer(-100.0);
  shifted.display_shift_px = 4.0;
  renderer.render(shifted, b);
  cv::Mat a_moved = cv::Mat::zeros(a.size(), a.type()) + 200;
  a.colRange(0, a.cols - 4).copyTo(a_moved.colRange(4, a.cols));
  const cv::Rect inner(20, 0, a.cols - 40, a.rows);
  EXPECT_LE(cv::norm(a_moved(inner), b(inner), cv::NORM_INF), 1.0);
}

TEST(DisplayRenderer, OtherFrameSizes) {
  SceneParams s;
  s.width_px = 1280;
  s.height_px = 720;
  s.scale.zero_px = 640.0;
  DisplayRenderer renderer(s);
  cv::Mat image;
  renderer.render(still_pointer(700.0), image);
  EXPECT_EQ(image.cols, 1280);
  EXPECT_EQ(image.rows, 720);
  EXPECT_LT(image.at<std::uint8_t>(s.pointer_top_px + 30, 700), 150);
}

TEST(DisplayRenderer, RejectsInconsistentScenes) {
  const auto rejects = [](auto mutate, const char* field) {
    SceneParams s;
    mutate(s);
    try {
      DisplayRenderer renderer(s);
      ADD_FAILURE() << "accepted a bad " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  rejects([](SceneParams& s) { s.width_px = 10; }, "width_px");
  rejects([](SceneParams& s) { s.pointer_bottom_px = s.pointer_top_px; }, "pointer rows");
  rejects([](SceneParams& s) { s.pointer_bottom_px = 10000; }, "pointer rows");
  rejects([](SceneParams& s) { s.pointer_sigma_px = 0.0; }, "pointer_sigma_px");
  rejects([](SceneParams& s) { s.scale.sign = 0; }, "scale.sign");
  rejects([](SceneParams& s) { s.white_dn = 300.0; }, "white_dn");
  rejects([](SceneParams& s) { s.jpeg_quality = 101; }, "jpeg_quality");
  rejects([](SceneParams& s) { s.read_noise_dn = -1.0; }, "read_noise_dn");
  // The field scenes (display_renderer_scenes_test.cpp).
  rejects([](SceneParams& s) { s.eyepiece.radius_px = -1.0; }, "eyepiece.radius_px");
  rejects([](SceneParams& s) { s.eyepiece.radius_px = 200.0, s.eyepiece.edge_sigma_px = 0.0; }, "edge_sigma_px");
  rejects([](SceneParams& s) { s.eyepiece.rim_vignetting = 1.0; }, "rim_vignetting");
  rejects([](SceneParams& s) { s.graduation.error_incr = -0.01; }, "graduation.error_incr");
  rejects([](SceneParams& s) { s.distortion.k1 = -0.4; }, "distortion");
  rejects([](SceneParams& s) { s.pointer_shape.kind = PointerKind::bar, s.pointer_shape.bar_width_px = 0.1; },
          "bar_width_px");
  rejects(
      [](SceneParams& s) {
        s.pointer_shape.kind = PointerKind::shadowed;
        s.pointer_shape.shadow_depth = 0.6;  // with pointer_depth 0.5: more than all the light
      },
      "shadow_depth");
  rejects([](SceneParams& s) { s.camera_thermal_tau_s = 0.0; }, "camera_thermal_tau_s");
}

}  // namespace
}  // namespace gyrod::sim
