#pragma once
// CLOCK_MONOTONIC in microseconds: the clock V4L2 MONOTONIC timestamps are taken on.

#include <cstdint>

#include <time.h>

namespace gyrod::capture {

inline std::int64_t monotonic_now_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

}  // namespace gyrod::capture
