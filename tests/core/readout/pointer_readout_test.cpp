// The per-frame readout on simulated frames: accuracy, tracking, re-acquisition,
// polarity, ticks in the pointer rows, every bad-input case, strided headers.
#include "core/readout/pointer_readout.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/error.hpp"
#include "tests/core/readout/sim_frames.hpp"

namespace gyrod::core::readout {
namespace {

using testing::config_for;
using testing::render_at;
using testing::scene_preset;

// Clean scene: pointer sigma 1.2 px, 2 DN noise; the bound is ~0.0026 px.
constexpr double kCleanTolerancePx = 0.015;

TEST(PointerReadout, ReadsCleanFramesAtEverySubPixelPhase) {
  const auto scene = scene_preset("clean");
  for (double x : {250.0, 250.2, 301.5, 333.77, 401.9}) {
    PointerReadout readout(config_for(scene));
    const PointerReading r = readout.process(render_at(scene, x, 7));
    ASSERT_TRUE(r.ok()) << name(r.status) << " at " << x;
    EXPECT_EQ(r.mode, ReadoutMode::acquired);
    EXPECT_NEAR(r.position_px, x, kCleanTolerancePx);
    EXPECT_NEAR(r.position_incr, (x - scene.scale.zero_px) / scene.scale.px_per_incr, kCleanTolerancePx / 15.0);
    EXPECT_GT(r.sigma_px, 0.0005);
    EXPECT_LT(r.sigma_px, 0.01);
    EXPECT_NEAR(r.sigma_incr, r.sigma_px / scene.scale.px_per_incr, 1e-12);
    EXPECT_NEAR(r.width_px, 1.2, 0.05);
    EXPECT_NEAR(r.contrast_dn, 0.5 * 200.0, 15.0);  // depth 0.5 of a ~190 DN ground
    EXPECT_GT(r.match_score, 0.9);                  // template of the configured 1.5 px against a 1.2-px line
    EXPECT_EQ(r.ground, FitGround::flat);
  }
}

TEST(PointerReadout, NegativeSignFlipsTheIncrements) {
  auto scene = scene_preset("clean");
  scene.scale.sign = -1;
  PointerReadout readout(config_for(scene));
  const PointerReading r = readout.process(render_at(scene, 290.0));
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.position_incr, (320.0 - 290.0) / scene.scale.px_per_incr, 0.002);
}

TEST(PointerReadout, TracksAMovingPointerAndReacquiresAfterAJump) {
  const auto scene = scene_preset("clean");
  testing::FrameMaker frames(scene);
  PointerReadout readout(config_for(scene));
  for (int i = 0; i < 30; ++i) {
    const double x = 300.0 + 0.07 * i;
    const PointerReading r = readout.process(frames.at(x, 100 + static_cast<std::uint64_t>(i)));
    ASSERT_TRUE(r.ok()) << i;
    EXPECT_EQ(r.mode, i == 0 ? ReadoutMode::acquired : ReadoutMode::tracked) << i;
    EXPECT_NEAR(r.position_px, x, kCleanTolerancePx);
  }
  EXPECT_TRUE(readout.tracking());
  // The pointer is 120 px away in the next frame (a gap, a knock): found again.
  const PointerReading jumped = readout.process(render_at(scene, 422.3, 5));
  ASSERT_TRUE(jumped.ok()) << name(jumped.status);
  EXPECT_EQ(jumped.mode, ReadoutMode::reacquired);
  EXPECT_NEAR(jumped.position_px, 422.3, kCleanTolerancePx);
  const PointerReading next = readout.process(render_at(scene, 422.4, 6));
  EXPECT_EQ(next.mode, ReadoutMode::tracked);
  // A jump within the tracking window is followed without a full search.
  const PointerReading small = readout.process(render_at(scene, 428.0, 8));
  EXPECT_EQ(small.mode, ReadoutMode::tracked);
  EXPECT_NEAR(small.position_px, 428.0, kCleanTolerancePx);
}

TEST(PointerReadout, BrightLightMarkOnDarkScale) {
  auto scene = scene_preset("clean");
  scene.polarity = sim::Polarity::bright_on_dark;
  const auto config = config_for(scene);
  ASSERT_EQ(config.polarity, Polarity::bright);
  PointerReadout readout(config);
  for (double x : {280.3, 355.65}) {
    const PointerReading r = readout.process(render_at(scene, x, 3));
    ASSERT_TRUE(r.ok()) << name(r.status);
    EXPECT_NEAR(r.position_px, x, kCleanTolerancePx);
  }
  // Read with the wrong polarity, the same frame shows no dark pointer.
  auto wrong = config;
  wrong.polarity = Polarity::dark;
  PointerReadout dark_readout(wrong);
  EXPECT_FALSE(dark_readout.process(render_at(scene, 280.3, 3)).ok());
}

TEST(PointerReadout, TicksInsideThePointerRows) {
  // The hard scene: ticks cross the pointer rows; a thin template would lock onto them.
  const auto scene = scene_preset("hard");
  testing::FrameMaker frames(scene);
  PointerReadout readout(config_for(scene));
  double worst = 0.0;
  int learned = 0;
  for (int i = 0; i < 120; ++i) {
    const double x = 290.0 + 0.35 * i;  // sweeps across several ticks, every sub-pixel phase
    const PointerReading r = readout.process(frames.at(x, 1000 + static_cast<std::uint64_t>(i)));
    ASSERT_TRUE(r.ok()) << i << ": " << name(r.status);
    worst = std::max(worst, std::abs(r.position_px - x));
    learned += r.ground == FitGround::learned ? 1 : 0;
    EXPECT_NE(r.ground, FitGround::flat);  // the ticks were seen
  }
  EXPECT_TRUE(readout.tick_masking_active());
  EXPECT_LT(worst, 0.08);
  EXPECT_GT(learned, 40);  // the background was learned where the pointer had not been
}

TEST(PointerReadout, TickMaskingOffInHardSceneIsWorse) {
  // Both ways of handling ticks off: the ticks spoil the fit (the test can fail).
  const auto scene = scene_preset("hard");
  auto config = config_for(scene);
  config.tuning.tick_masking = TickMasking::off;
  config.tuning.learn_background = false;
  PointerReadout plain(config);
  PointerReadout full(config_for(scene));
  double plain_sq = 0.0;
  double full_sq = 0.0;
  int plain_ok = 0;
  const int frames = 40;
  testing::FrameMaker maker(scene);
  for (int i = 0; i < frames; ++i) {
    const double x = 311.0 + 0.1 * i;  // next to the ticks at 304.7 and 320
    const cv::Mat frame = maker.at(x, 50 + static_cast<std::uint64_t>(i));
    const PointerReading a = plain.process(frame);
    const PointerReading b = full.process(frame);
    if (a.ok()) {
      plain_sq += (a.position_px - x) * (a.position_px - x);
      ++plain_ok;
    }
    ASSERT_TRUE(b.ok());
    full_sq += (b.position_px - x) * (b.position_px - x);
  }
  // Unhandled ticks fail the confidence checks, or bias the readings that pass them.
  const bool worse = plain_ok < frames || plain_sq / plain_ok > 2.0 * full_sq / frames;
  EXPECT_TRUE(worse) << plain_ok << " ok, RMS " << std::sqrt(plain_sq / std::max(1, plain_ok)) << " vs "
                     << std::sqrt(full_sq / frames);
}

TEST(PointerReadout, BadFramesGiveAReasonAndNoNumber) {
  const auto scene = scene_preset("clean");
  PointerReadout readout(config_for(scene));
  auto expect_status = [&](const cv::Mat& frame, ReadoutStatus status) {
    const PointerReading r = readout.process(frame);
    EXPECT_EQ(r.status, status) << "got " << name(r.status);
    EXPECT_TRUE(std::isnan(r.position_px));
    EXPECT_TRUE(std::isnan(r.position_incr));
    EXPECT_TRUE(std::isnan(r.sigma_px));
  };
  expect_status(cv::Mat(), ReadoutStatus::empty_frame);
  expect_status(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(128)), ReadoutStatus::wrong_type);
  expect_status(cv::Mat(480, 640, CV_16UC1, cv::Scalar::all(128)), ReadoutStatus::wrong_type);
  expect_status(cv::Mat(200, 640, CV_8UC1, cv::Scalar::all(128)), ReadoutStatus::wrong_size);  // misses the rows
  expect_status(cv::Mat(480, 640, CV_8UC1, cv::Scalar::all(0)), ReadoutStatus::too_dark);
  expect_status(cv::Mat(480, 640, CV_8UC1, cv::Scalar::all(255)), ReadoutStatus::saturated);
  expect_status(cv::Mat(480, 640, CV_8UC1, cv::Scalar::all(180)), ReadoutStatus::no_pointer);
  // The first good frame fixed the size: another size is refused.
  ASSERT_TRUE(readout.process(render_at(scene, 300.0)).ok());
  expect_status(cv::Mat(240, 320, CV_8UC1, cv::Scalar::all(128)), ReadoutStatus::wrong_size);
  ASSERT_TRUE(readout.process(render_at(scene, 300.1)).ok());
  readout.reset();  // a new measurement may change the size
  EXPECT_NE(readout.process(cv::Mat(400, 600, CV_8UC1, cv::Scalar::all(180))).status, ReadoutStatus::wrong_size);
}

TEST(PointerReadout, ConfiguredFrameSizeIsEnforced) {
  const auto scene = scene_preset("clean");
  auto config = config_for(scene);
  config.image_width_px = 800;
  config.image_height_px = 600;
  PointerReadout readout(config);
  EXPECT_EQ(readout.process(render_at(scene, 300.0)).status, ReadoutStatus::wrong_size);
}

TEST(PointerReadout, NoPointerInTheRows) {
  auto scene = scene_preset("hard");  // ticks and JPEG, but no pointer
  scene.pointer_depth = 0.0;
  PointerReadout readout(config_for(scene));
  for (int i = 0; i < 5; ++i) {
    const PointerReading r = readout.process(render_at(scene, 300.0, static_cast<std::uint64_t>(i)));
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(r.status == ReadoutStatus::no_pointer || r.status == ReadoutStatus::low_confidence) << name(r.status);
    EXPECT_TRUE(std::isnan(r.position_px));
  }
}

TEST(PointerReadout, DimAndOverexposedFrames) {
  auto dim = scene_preset("clean");
  dim.white_dn = 12.0;  // ground 12 DN: the pointer is 6 DN deep
  PointerReadout dim_readout(config_for(dim));
  EXPECT_EQ(dim_readout.process(render_at(dim, 300.0)).status, ReadoutStatus::too_dark);

  auto hot = scene_preset("clean");
  hot.white_dn = 230.0;
  PointerReadout hot_readout(config_for(hot));
  cv::Mat frame = render_at(hot, 300.0);
  frame.convertTo(frame, CV_8UC1, 1.25);  // overexposed: the ground clips at 255
  EXPECT_EQ(hot_readout.process(frame).status, ReadoutStatus::saturated);
}

TEST(PointerReadout, PointerAtTheEdge) {
  const auto scene = scene_preset("clean");
  PointerReadout readout(config_for(scene));
  for (double x : {2.3, 636.8}) {
    const PointerReading r = readout.process(render_at(scene, x));
    EXPECT_EQ(r.status, ReadoutStatus::pointer_at_edge) << x << ": " << name(r.status);
    EXPECT_TRUE(std::isnan(r.position_px));
  }
  // The usable columns may end before the image does (the scale's end).
  auto config = config_for(scene);
  config.pointer_columns = {100, 400};
  PointerReadout limited(config);
  EXPECT_EQ(limited.process(render_at(scene, 396.0)).status, ReadoutStatus::pointer_at_edge);
  const PointerReading inside = limited.process(render_at(scene, 300.0));
  EXPECT_TRUE(inside.ok());
}

TEST(PointerReadout, LowConfidenceWhenThePointerIsNotAsConfigured) {
  auto scene = scene_preset("clean");
  scene.pointer_sigma_px = 6.0;  // far wider than allowed
  auto config = config_for(scene);
  config.tuning.pointer_sigma_px = 1.5;
  config.tuning.max_width_px = 3.0;
  config.tuning.min_match_score = 0.5;
  PointerReadout readout(config);
  const PointerReading r = readout.process(render_at(scene, 300.0));
  EXPECT_EQ(r.status, ReadoutStatus::low_confidence) << name(r.status);
  EXPECT_NE(r.confidence_flags & confidence::bad_width, 0U);
  EXPECT_TRUE(std::isnan(r.position_px));
  EXPECT_GT(r.width_px, 3.0);  // the figure that explains it is there
}

TEST(PointerReadout, TwoPointerLikeLinesAreAmbiguous) {
  const auto scene = scene_preset("clean");
  cv::Mat frame = render_at(scene, 300.0);
  // Paint a second, equally dark line 150 px away into the pointer rows.
  for (int y = scene.pointer_top_px; y < scene.pointer_bottom_px; ++y) {
    for (int x = 440; x < 461; ++x) {
      const double g = std::exp(-0.5 * (x - 450.4) * (x - 450.4) / (1.2 * 1.2));
      frame.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(frame.at<std::uint8_t>(y, x) * (1.0 - 0.5 * g));
    }
  }
  PointerReadout readout(config_for(scene));
  const PointerReading r = readout.process(frame);
  EXPECT_EQ(r.status, ReadoutStatus::low_confidence);
  EXPECT_NE(r.confidence_flags & confidence::ambiguous, 0U);
}

TEST(PointerReadout, StridedAndRoiHeadersReadTheSame) {
  const auto scene = scene_preset("clean");
  const cv::Mat frame = render_at(scene, 321.37);
  // A driver buffer with 64 bytes of padding per line, wrapped without copying.
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(480 * (640 + 64)), 77);
  cv::Mat padded(480, 640, CV_8UC1, buffer.data(), 640 + 64);
  frame.copyTo(padded);
  ASSERT_EQ(padded.data, buffer.data());  // still the same memory: copyTo kept the header
  // And a ROI of a larger image.
  cv::Mat big(600, 800, CV_8UC1, cv::Scalar::all(50));
  frame.copyTo(big(cv::Rect(100, 60, 640, 480)));
  const cv::Mat roi = big(cv::Rect(100, 60, 640, 480));

  PointerReadout a(config_for(scene));
  PointerReadout b(config_for(scene));
  PointerReadout c(config_for(scene));
  const PointerReading ra = a.process(frame);
  const PointerReading rb = b.process(padded);
  const PointerReading rc = c.process(roi);
  ASSERT_TRUE(ra.ok() && rb.ok() && rc.ok());
  EXPECT_EQ(ra.position_px, rb.position_px);
  EXPECT_EQ(ra.position_px, rc.position_px);
}

TEST(PointerReadout, InvalidConfigThrowsOnConstruction) {
  ReadoutConfig config;
  config.tuning.track_half_width_px = 0;
  EXPECT_THROW(PointerReadout{config}, InputError);
}

TEST(PointerReadout, CameraShiftIsDetectedAndOptionallyCompensated) {
  const auto scene = scene_preset("clean");
  auto config = config_for(scene);
  config.shift.tick_rows = {scene.short_tick_top_px, scene.tick_bottom_px};
  config.shift.reference_frames = 5;
  auto compensated_config = config;
  compensated_config.shift.compensate = true;
  PointerReadout flagging(config);
  PointerReadout compensating(compensated_config);
  const double u = 1.234;  // the gyro's reading stays; the camera moves by 2.3 px
  const double x_display = scene.scale.zero_px + scene.scale.px_per_incr * u;
  PointerReading a;
  PointerReading b;
  testing::FrameMaker frames(scene);
  for (int i = 0; i < 40; ++i) {
    const double shift = i < 20 ? 0.0 : 2.3;
    const cv::Mat frame = frames.at(x_display, 200 + static_cast<std::uint64_t>(i), shift);
    a = flagging.process(frame);
    b = compensating.process(frame);
    ASSERT_TRUE(a.ok() && b.ok()) << i;
    if (i == 19) {
      EXPECT_FALSE(a.camera_moved);
      EXPECT_NEAR(a.camera_shift_px, 0.0, 0.02);
    }
  }
  EXPECT_TRUE(a.camera_moved);
  EXPECT_NEAR(a.camera_shift_px, 2.3, 0.03);
  EXPECT_FALSE(a.shift_compensated);
  EXPECT_NEAR(a.position_incr, u + 2.3 / scene.scale.px_per_incr, 0.003);  // uncorrected: off by the shift
  EXPECT_TRUE(b.shift_compensated);
  EXPECT_NEAR(b.position_incr, u, 0.003);
}

}  // namespace
}  // namespace gyrod::core::readout
