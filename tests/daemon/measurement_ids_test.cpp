// Measurement ids come from one allocator: never the same twice, whatever the pace.
#include "daemon/measurement_ids.hpp"

#include <set>

#include <gtest/gtest.h>

namespace gyrod::daemon {
namespace {

// Hardening: 6 x START/STOP in one second gave -gyro, -2, -3, -2, -3, -2 (the old
// new_id() remembered one id and looked for files the journal had not written yet).
TEST(MeasurementIds, ManyInOneSecondAreAllDifferent) {
  MeasurementIds ids;
  const auto now = std::chrono::system_clock::time_point(std::chrono::seconds(1740824102));  // 2025-03-01 10:15:02
  std::set<std::string> seen;
  for (int i = 0; i < 50; ++i) {
    const MeasurementId id = ids.next(config::MeasurementKind::gyro, now);
    EXPECT_TRUE(seen.insert(std::string(id.view())).second) << id.view();
  }
  EXPECT_EQ(seen.count("20250301-101502-gyro"), 1u);
  EXPECT_EQ(seen.count("20250301-101502-gyro-2"), 1u);
  EXPECT_EQ(seen.count("20250301-101502-gyro-50"), 1u);
  // Another kind in the same second has its own names.
  EXPECT_EQ(ids.next(config::MeasurementKind::tape_zero, now).view(), "20250301-101502-tape-zero");
}

TEST(MeasurementIds, IdsTakenElsewhereAreSkippedAndAClockGoingBackRepeatsNothing) {
  std::set<std::string> on_disk{"20250301-101502-gyro", "20250301-101502-gyro-2"};
  MeasurementIds ids([&](const MeasurementId& id) { return on_disk.count(std::string(id.view())) != 0; });
  const auto t = std::chrono::system_clock::time_point(std::chrono::seconds(1740824102));
  EXPECT_EQ(ids.next(config::MeasurementKind::gyro, t).view(), "20250301-101502-gyro-3");
  EXPECT_EQ(ids.next(config::MeasurementKind::gyro, t + std::chrono::seconds(1)).view(), "20250301-101503-gyro");
  // NTP steps the clock back a second: the names of that second are not handed out again.
  EXPECT_EQ(ids.next(config::MeasurementKind::gyro, t).view(), "20250301-101502-gyro-4");
}

}  // namespace
}  // namespace gyrod::daemon
