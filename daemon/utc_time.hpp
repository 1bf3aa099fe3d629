#pragma once
// Wall-clock time as text: ISO 8601 UTC for records, a compact form for ids.

#include <chrono>
#include <string>

namespace gyrod::daemon {

/// "2025-03-01T10:15:02Z"
[[nodiscard]] std::string utc_iso8601(std::chrono::system_clock::time_point t);
/// "20250301-101502"
[[nodiscard]] std::string utc_compact(std::chrono::system_clock::time_point t);

}  // namespace gyrod::daemon
