#include "daemon/output_buffer.hpp"

#include <gtest/gtest.h>

namespace gyrod::daemon {
namespace {

TEST(OutputBuffer, WholeRecordsOrNothing) {
  OutputBuffer b(10);
  EXPECT_TRUE(b.append("abcd"));
  EXPECT_TRUE(b.append("efgh"));
  EXPECT_FALSE(b.append("ijk"));  // 11 > 10: refused whole
  EXPECT_EQ(b.pending(), "abcdefgh");
  b.consume(6);
  EXPECT_EQ(b.pending(), "gh");
  EXPECT_TRUE(b.append("12345678"));  // fits after compaction
  EXPECT_EQ(b.pending(), "gh12345678");
  EXPECT_EQ(b.free(), 0u);
  b.consume(100);
  EXPECT_TRUE(b.empty());
  EXPECT_TRUE(b.append("0123456789"));
}

}  // namespace
}  // namespace gyrod::daemon
