#include "daemon/led_pattern.hpp"

namespace gyrod::daemon {

std::chrono::milliseconds BlinkPattern::period() const {
  std::chrono::milliseconds total{0};
  for (std::size_t i = 0; i < step_count; ++i) total += std::chrono::milliseconds(steps_ms[i]);
  return total;
}

bool BlinkPattern::level_at(std::chrono::milliseconds since_start) const {
  const auto p = period();
  if (step_count == 0 || p.count() <= 0) return steady_level;
  auto t = std::chrono::milliseconds(since_start.count() % p.count());
  if (t.count() < 0) t += p;
  for (std::size_t i = 0; i < step_count; ++i) {
    if (t < std::chrono::milliseconds(steps_ms[i])) return i % 2 == 0;
    t -= std::chrono::milliseconds(steps_ms[i]);
  }
  return false;
}

std::chrono::milliseconds BlinkPattern::until_change(std::chrono::milliseconds since_start) const {
  const auto p = period();
  if (step_count == 0 || p.count() <= 0) return std::chrono::milliseconds::max();
  auto t = std::chrono::milliseconds(since_start.count() % p.count());
  if (t.count() < 0) t += p;
  for (std::size_t i = 0; i < step_count; ++i) {
    const std::chrono::milliseconds step(steps_ms[i]);
    if (t < step) return step - t;
    t -= step;
  }
  return std::chrono::milliseconds(1);
}

}  // namespace gyrod::daemon
