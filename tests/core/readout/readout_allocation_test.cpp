// No allocation per frame after warm-up: this binary replaces the global operator new
// and counts every allocation made while the readout processes frames.
#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "core/readout/pointer_readout.hpp"
#include "tests/core/readout/sim_frames.hpp"

namespace {

std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};

void* counted_allocation(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  void* p = std::malloc(size == 0 ? 1 : size);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}

void* counted_aligned_allocation(std::size_t size, std::align_val_t alignment) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  const auto a = static_cast<std::size_t>(alignment);
  void* p = std::aligned_alloc(a, (size + a - 1) / a * a);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}

}  // namespace

// NOLINTBEGIN(cppcoreguidelines-no-malloc): the point of this file
void* operator new(std::size_t size) {
  return counted_allocation(size);
}
void* operator new[](std::size_t size) {
  return counted_allocation(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_allocation(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_allocation(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  return counted_aligned_allocation(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return counted_aligned_allocation(size, alignment);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
// NOLINTEND(cppcoreguidelines-no-malloc)

namespace gyrod::core::readout {
namespace {

// Allocations made by `work` alone.
template <typename Work>
long allocations_during(Work&& work) {
  g_allocations = 0;
  g_counting = true;
  work();
  g_counting = false;
  return g_allocations.load();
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
  for (const char* preset : {"clean", "hard"}) {
    const auto scene = testing::scene_preset(preset);
    const std::vector<cv::Mat> frames = sweep(scene, 150);
    auto config = testing::config_for(scene);
    config.shift.tick_rows = {scene.short_tick_top_px, scene.tick_bottom_px};
    config.shift.interval_frames = 7;  // the shift monitor runs inside the measured frames too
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
    EXPECT_EQ(allocations, 0) << preset;
    EXPECT_GT(tracked, 130) << preset;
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
