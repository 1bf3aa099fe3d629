#include "capture/pacing.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"

namespace gyrod::capture {

Pacing Pacing::parse(std::string_view text) {
  if (text == "max") return as_fast_as_possible();
  if (text == "realtime" || text == "real-time") return realtime();
  double factor = 0.0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, factor);
  if (ec != std::errc() || ptr != end || !std::isfinite(factor) || factor <= 0.0 || factor > 1e6) {
    throw InputError("--speed '" + std::string(text) +
                     "': expected max, realtime or a positive speed factor such as 4 or 0.5");
  }
  return {Mode::timestamps, factor};
}

std::string Pacing::describe() const {
  if (mode == Mode::max) return "max (as fast as frames are taken, none dropped)";
  if (speed == 1.0) return "real time";
  char text[64];
  std::snprintf(text, sizeof text, "%gx real time", speed);
  return text;
}

}  // namespace gyrod::capture
