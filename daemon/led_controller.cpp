#include "daemon/led_controller.hpp"

#include <algorithm>

namespace gyrod::daemon {

const char* to_string(Led led) {
  switch (led) {
    case Led::pointer:
      return "pointer";
    case Led::converged:
      return "converged";
    case Led::fault:
      return "fault";
    case Led::heartbeat:
      break;
  }
  return "heartbeat";
}

LedController::LedController(LedBackend& backend) : backend_(backend) {}

void LedController::set_pattern(Led led, const BlinkPattern& pattern, Millis now) {
  State& s = leds_[static_cast<std::size_t>(led)];
  if (*s.pattern == pattern) return;
  s.pattern = &pattern;
  s.started = now;
}

const BlinkPattern& LedController::pattern(Led led) const {
  return *leds_[static_cast<std::size_t>(led)].pattern;
}

LedController::Millis LedController::update(Millis now) {
  Millis next = Millis::max();
  for (std::size_t i = 0; i < kLedCount; ++i) {
    State& s = leds_[i];
    const Millis since = now - s.started;
    const bool level = s.pattern->level_at(since);
    if (s.written != level) {
      backend_.set(static_cast<Led>(i), level);
      s.written = level;
    }
    const Millis until = s.pattern->until_change(since);
    if (until != Millis::max()) next = std::min(next, now + until);
  }
  return next;
}

void LedController::set_all(bool lit, Millis now) {
  for (std::size_t i = 0; i < kLedCount; ++i)
    set_pattern(static_cast<Led>(i), lit ? patterns::kOn : patterns::kOff, now);
  (void)update(now);
}

}  // namespace gyrod::daemon
