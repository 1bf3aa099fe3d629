// No allocation per frame after warm-up: this binary links the counting allocator
// (tests/support) and counts every allocation made while the readout processes frames.
#include <vector>

#include <gtest/gtest.h>

#include "core/readout/pointer_readout.hpp"
#include "tests/core/readout/sim_frames.hpp"
#include "tests/support/counting_allocator.hpp"

namespace gyrod::core::readout {
namespace {

// Allocations made by `work` alone.
template <typename Work>
long allocations_during(Work&& work) {
  const std::uint64_t before = gyrod::testing::allocation_count();
  work();
  return static_cast<long>(gyrod::testing::allocation_count() - before);
}

std::vector<cv::Mat> sweep(const sim::SceneParams& scene, int count) {
  std::vector<cv::Mat> frames;
  testing::FrameMaker maker(scene);
  for (int i = 0; i < count; ++i) frames.push_back(maker.at(300.0 + 0.3 * i, static_cast<std::uint64_t>(i) + 1));
  return frames;
}

TEST(ReadoutAllocation, CounterSeesAllocations) {
  // The counter works: a vector allocates (else the tests below prove nothing).
  EXPECT_GT(allocations_during([] {
              std::vector<int> v(100);
              v[3] = 1;
              EXPECT_EQ(v[3], 1);
            }),
            0);
}

TEST(ReadoutAllocation, TrackingAllocatesNothingAfterWarmUp) {
  // Both scales; the tick scale builds its reference (frame 25) inside the counted frames.
  for (const ScaleMode mode : {ScaleMode::linear, ScaleMode::ticks}) {
    for (const char* preset : {"clean", "hard"}) {
      const auto scene = testing::scene_preset(preset);
      const std::vector<cv::Mat> frames = sweep(scene, 150);
      auto config = testing::config_for(scene, mode);
      if (mode == ScaleMode::linear) config.shift.tick_rows = {scene.short_tick_top_px, scene.tick_bottom_px};
      PointerReadout readout(config);
      PointerReading reading;
      for (int i = 0; i < 10; ++i) readout.process(frames[static_cast<std::size_t>(i)], reading);  // warm-up
      int tracked = 0;
      const long allocations = allocations_during([&] {
        for (std::size_t i = 10; i < frames.size(); ++i) {
          readout.process(frames[i], reading);
          tracked += reading.mode == ReadoutMode::tracked ? 1 : 0;
        }
      });
      EXPECT_EQ(allocations, 0) << preset << " " << name(mode);
      EXPECT_GT(tracked, 130) << preset << " " << name(mode);
      EXPECT_EQ(readout.tick_scale().state(), TickScaleState::ready) << preset << " " << name(mode);
      if (mode == ScaleMode::ticks) {
        EXPECT_TRUE(reading.ok()) << preset << ": " << name(reading.status);
      }
    }
  }
}

TEST(ReadoutAllocation, ReacquisitionAllocatesNothingEither) {
  const auto scene = testing::scene_preset("hard");
  const std::vector<cv::Mat> frames = sweep(scene, 30);
  PointerReadout readout(testing::config_for(scene));
  PointerReading reading;
  readout.process(frames[0], reading);
  const long allocations = allocations_during([&] {
    for (const cv::Mat& frame : frames) {
      readout.drop_track();
      readout.process(frame, reading);
    }
  });
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace gyrod::core::readout
