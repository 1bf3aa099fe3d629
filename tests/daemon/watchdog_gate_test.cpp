#include <gtest/gtest.h>

#include "daemon/systemd_notifier.hpp"

namespace gyrod::daemon {
namespace {

TEST(WatchdogGate, PingsOnlyWhenEveryCounterMoved) {
  WatchdogGate gate;
  std::uint64_t c[3] = {0, 0, 0};
  EXPECT_FALSE(gate.should_ping(c, 3));  // baseline
  EXPECT_EQ(gate.stalled_mask(), 0u);
  c[0] = 1;
  c[1] = 5;
  c[2] = 2;
  EXPECT_TRUE(gate.should_ping(c, 3));
  c[0] = 2;
  c[2] = 3;  // processing (1) did not move
  EXPECT_FALSE(gate.should_ping(c, 3));
  EXPECT_EQ(gate.stalled_mask(), 2u);
  c[0] = 3;
  c[1] = 6;
  c[2] = 4;
  EXPECT_TRUE(gate.should_ping(c, 3)) << "recovers once everything moves again";
  EXPECT_FALSE(gate.should_ping(c, 3));
  EXPECT_EQ(gate.stalled_mask(), 7u);
}

}  // namespace
}  // namespace gyrod::daemon
