// Stress under threads (run under ThreadSanitizer too): the SPSC frame queue with
// millions of items and random delays on both sides, the zero-copy buffer hand-off with
// its return path, and the whole capture path through the fake device.
#include <array>
#include <atomic>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "capture/frame_queue.hpp"
#include "capture_test_support.hpp"

namespace gyrod::capture {
namespace {

#ifdef GYROD_SANITIZED
constexpr std::uint64_t kItems = 400'000;  // a few seconds under TSan
constexpr std::int64_t kFrames = 3'000;
#else
constexpr std::uint64_t kItems = 2'000'000;
constexpr std::int64_t kFrames = 30'000;
#endif
constexpr std::size_t kCapacity = 36;  // as the capture's ticket queue

// Now and then a short pause, so both the empty and the full queue get exercised.
void jitter(std::mt19937& rng, unsigned one_in) {
  if (rng() % one_in == 0) std::this_thread::sleep_for(std::chrono::microseconds(rng() % 200));
}

TEST(FrameQueueStress, BlockingHandOffLosesAndReordersNothing) {
  FrameQueue<std::uint64_t> queue(kCapacity);
  std::thread producer([&] {
    std::mt19937 rng(1);
    for (std::uint64_t i = 0; i < kItems; ++i) {
      while (!queue.push(i, std::chrono::milliseconds(100))) {
      }
      jitter(rng, 20000);
    }
  });
  std::mt19937 rng(2);
  std::uint64_t expected = 0;
  std::uint64_t item = 0;
  while (expected < kItems) {
    ASSERT_TRUE(queue.pop(item, std::chrono::seconds(10))) << "stuck at " << expected;
    ASSERT_EQ(item, expected);
    ++expected;
    jitter(rng, 20000);
  }
  producer.join();
  EXPECT_FALSE(queue.try_pop(item));
}

TEST(FrameQueueStress, DropPolicyCountsExactlyWhatItDrops) {
  FrameQueue<std::uint64_t> queue(4);
  std::atomic<bool> done{false};
  std::uint64_t dropped = 0;
  std::thread producer([&] {
    std::mt19937 rng(3);
    for (std::uint64_t i = 0; i < kItems; ++i) {
      if (!queue.try_push(i)) ++dropped;
      jitter(rng, 5000);
    }
    done.store(true);
  });
  std::mt19937 rng(4);
  std::uint64_t received = 0;
  std::uint64_t last = 0;
  bool first = true;
  std::uint64_t item = 0;
  while (true) {
    if (!queue.pop(item, std::chrono::milliseconds(5))) {
      if (done.load() && !queue.try_pop(item)) break;
      continue;
    }
    EXPECT_TRUE(first || item > last);
    first = false;
    last = item;
    ++received;
    jitter(rng, 3000);
  }
  producer.join();
  EXPECT_EQ(received + dropped, kItems);
  EXPECT_GT(received, 0U);
}

// The capture's zero-copy pattern: buffer indices travel, the pixels stay in a pool;
// the consumer hands each index back through a second queue.
TEST(FrameQueueStress, ZeroCopyBuffersComeBackIntactThroughTheReturnQueue) {
  constexpr std::size_t kBuffers = 6;
  std::array<std::array<std::uint64_t, 16>, kBuffers> pool{};
  FrameQueue<std::uint32_t> full(kBuffers);
  FrameQueue<std::uint32_t> empty(kBuffers);
  for (std::uint32_t i = 0; i < kBuffers; ++i) ASSERT_TRUE(empty.try_push(i));
  std::thread producer([&] {
    std::mt19937 rng(5);
    std::uint32_t index = 0;
    for (std::uint64_t n = 0; n < kItems / 2; ++n) {
      while (!empty.pop(index, std::chrono::milliseconds(100))) {
      }
      for (auto& word : pool[index]) word = n;  // "the driver fills the buffer"
      while (!full.push(index, std::chrono::milliseconds(100))) {
      }
      jitter(rng, 20000);
    }
  });
  std::mt19937 rng(6);
  std::uint32_t index = 0;
  for (std::uint64_t n = 0; n < kItems / 2; ++n) {
    ASSERT_TRUE(full.pop(index, std::chrono::seconds(10)));
    for (const auto word : pool[index]) ASSERT_EQ(word, n);
    jitter(rng, 20000);
    ASSERT_TRUE(empty.try_push(index));
  }
  producer.join();
}

TEST(CaptureStress, EveryFrameArrivesIntactThroughTheWholeCapturePath) {
  FakeDeviceConfig device;
  device.pacing = Pacing::as_fast_as_possible();
  CaptureSettings settings;
  settings.overflow = OverflowPolicy::block;
  settings.camera.buffer_count = 4;
  auto fc = testing::make_fake_capture(std::make_unique<testing::PatternSource>(kFrames, 16, 8), device, settings);
  std::mt19937 rng(7);
  std::int64_t n = 0;
  Frame frame;
  Frame held;
  while (fc.capture->pop(frame, std::chrono::seconds(10)) == PopResult::frame) {
    ASSERT_EQ(frame.sequence(), n);
    ASSERT_EQ(testing::PatternSource::index_of(frame.grey()), n);
    ASSERT_EQ(frame.grey().at<std::uint8_t>(7, 15), testing::PatternSource::pixel(n, 15, 7));
    ++n;
    if (rng() % 500 == 0) std::this_thread::sleep_for(std::chrono::microseconds(rng() % 2000));
    if (rng() % 7 == 0) {
      held = std::move(frame);  // keep one frame a while: its buffer must not be refilled
    } else if (held.valid()) {
      ASSERT_EQ(held.grey().at<std::uint8_t>(3, 11), testing::PatternSource::pixel(held.sequence(), 11, 3));
      if (rng() % 3 == 0) held.release();
    }
  }
  held.release();
  EXPECT_EQ(n, kFrames);
  EXPECT_EQ(fc.capture->counters().lost, 0);
  EXPECT_EQ(fc.capture->state(), CaptureState::ended);
}

}  // namespace
}  // namespace gyrod::capture
