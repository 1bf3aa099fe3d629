#include "daemon/utc_time.hpp"

#include <ctime>

namespace gyrod::daemon {

namespace {

std::string format(std::chrono::system_clock::time_point t, const char* pattern) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(t);
  std::tm utc{};
  ::gmtime_r(&seconds, &utc);
  char text[32];
  const std::size_t n = std::strftime(text, sizeof text, pattern, &utc);
  return std::string(text, n);
}

}  // namespace

std::string utc_iso8601(std::chrono::system_clock::time_point t) {
  return format(t, "%Y-%m-%dT%H:%M:%SZ");
}
std::string utc_compact(std::chrono::system_clock::time_point t) {
  return format(t, "%Y%m%d-%H%M%S");
}

}  // namespace gyrod::daemon
