// The HISTORY ring: bounded bins that merge pairwise as the measurement grows, so that
// it always covers the whole measurement; no allocation after construction.
#include "daemon/history_ring.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/support/counting_allocator.hpp"

namespace gyrod::daemon {
namespace {

TEST(HistoryRing, KeepsTheWholeMeasurementInBoundedBins) {
  HistoryRing ring(64, 0.2);
  EXPECT_EQ(ring.size(), 0U);
  double lo = 1e9;
  double hi = -1e9;
  std::int64_t n = 0;
  // Two hours at 25 fps: far more than 64 bins of 0.2 s.
  for (double t = 0.0; t < 7200.0; t += 0.04, ++n) {
    const double u = 6.0 * std::cos(0.0138 * t);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    ring.add(t, u);
    ASSERT_LE(ring.size(), ring.capacity());
  }
  EXPECT_EQ(ring.samples(), n);
  EXPECT_GE(ring.size(), ring.capacity() / 2);  // merging halves, never less
  EXPECT_GE(ring.bin_s() * static_cast<double>(ring.capacity()), 7200.0);
  std::int64_t counted = 0;
  double min_seen = 1e9;
  double max_seen = -1e9;
  double previous_t = -1.0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const auto& b = ring.bin(i);
    if (b.count == 0) continue;
    counted += b.count;
    min_seen = std::min(min_seen, b.position_min_incr);
    max_seen = std::max(max_seen, b.position_max_incr);
    EXPECT_GT(b.t_s(), previous_t);
    EXPECT_GE(b.position_incr(), b.position_min_incr);
    EXPECT_LE(b.position_incr(), b.position_max_incr);
    previous_t = b.t_s();
  }
  EXPECT_EQ(counted, n);  // every sample is in exactly one bin
  EXPECT_DOUBLE_EQ(min_seen, lo);
  EXPECT_DOUBLE_EQ(max_seen, hi);
  EXPECT_NEAR(ring.bin(0).t_s(), ring.bin_s() / 2, ring.bin_s() * 0.01);
}

TEST(HistoryRing, GapsStayEmptyAndClearStartsAgain) {
  HistoryRing ring(16, 1.0);
  ring.add(0.5, 1.0);
  ring.add(5.5, 2.0);  // four empty bins between
  ASSERT_EQ(ring.size(), 6U);
  EXPECT_EQ(ring.bin(1).count, 0);
  EXPECT_EQ(ring.bin(5).count, 1);
  ring.add(std::nan(""), 3.0);  // ignored
  EXPECT_EQ(ring.samples(), 2);
  ring.clear();
  EXPECT_EQ(ring.size(), 0U);
  EXPECT_DOUBLE_EQ(ring.bin_s(), 1.0);
  ring.add(100.0, 4.0);  // a new measurement's origin is its first sample
  EXPECT_EQ(ring.size(), 1U);
}

TEST(HistoryRing, AddsWithoutAllocating) {
  HistoryRing ring(1024, 0.2);
  const auto before = gyrod::testing::allocation_count();
  for (double t = 0.0; t < 3600.0; t += 0.04) ring.add(t, std::sin(t));
  EXPECT_EQ(gyrod::testing::allocation_count(), before);
}

}  // namespace
}  // namespace gyrod::daemon
