// The camera-shift monitor follows the tick comb across sub-pixel and multi-pitch moves.
#include "core/readout/camera_shift_monitor.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/core/readout/sim_frames.hpp"

namespace gyrod::core::readout {
namespace {

using testing::scene_preset;

TEST(CameraShiftMonitor, MeasuresSubPixelShifts) {
  const auto scene = scene_preset("clean");
  CameraShiftMonitor monitor({.zero_px = 320.0, .px_per_incr = 15.625, .sign = 1},
                             {scene.short_tick_top_px, scene.tick_bottom_px}, Polarity::dark, 0.3);
  monitor.reserve(scene.width_px);
  testing::FrameMaker frames(scene);
  const CameraShift first = monitor.update(frames.at(300.0, 1, 0.0), {});
  ASSERT_TRUE(first.valid);
  EXPECT_EQ(first.shift_px, 0.0);
  EXPECT_NEAR(first.scale_offset_px, 0.0, 0.02);  // the ticks sit where the config says
  // Still camera, fresh noise: the scatter of the checks becomes known and is small.
  CameraShift still;
  for (int i = 0; i < 8; ++i) still = monitor.update(frames.at(300.0, 10 + static_cast<std::uint64_t>(i)), {});
  EXPECT_NEAR(still.shift_px, 0.0, 0.01);
  EXPECT_GT(still.shift_sd_px, 0.0);
  EXPECT_LT(still.shift_sd_px, 0.01);
  for (double shift : {0.05, 0.2, -0.37, 1.1}) {
    const CameraShift s = monitor.update(frames.at(300.0, 2, shift), {});
    ASSERT_TRUE(s.valid);
    EXPECT_NEAR(s.shift_px, shift, 0.01) << shift;
    EXPECT_EQ(s.moved, std::abs(shift) > 0.3) << shift;
  }
}

TEST(CameraShiftMonitor, FollowsADriftBeyondOnePitch) {
  const auto scene = scene_preset("clean");
  CameraShiftMonitor monitor({.zero_px = 320.0, .px_per_incr = 15.625, .sign = 1},
                             {scene.short_tick_top_px, scene.tick_bottom_px}, Polarity::dark, 0.3);
  monitor.reserve(scene.width_px);
  testing::FrameMaker frames(scene);
  CameraShift s;
  for (int i = 0; i <= 8; ++i) s = monitor.update(frames.at(300.0, 3, 3.0 * i), {});  // 24 px in 3-px steps
  EXPECT_NEAR(s.shift_px, 24.0, 0.03);
  monitor.reset();
  EXPECT_EQ(monitor.update(frames.at(300.0, 3, 24.0), {}).shift_px, 0.0);
}

TEST(CameraShiftMonitor, NoTicksNoVerdict) {
  auto scene = scene_preset("clean");
  scene.tick_depth = 0.0;
  CameraShiftMonitor monitor({.zero_px = 320.0, .px_per_incr = 15.625, .sign = 1}, {165, 215}, Polarity::dark, 0.3);
  monitor.reserve(scene.width_px);
  testing::FrameMaker frames(scene);
  const CameraShift s = monitor.update(frames.at(300.0), {});
  EXPECT_FALSE(s.valid);
  EXPECT_FALSE(s.moved);
  EXPECT_TRUE(std::isnan(s.shift_px));
}

}  // namespace
}  // namespace gyrod::core::readout
