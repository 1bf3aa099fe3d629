#include "daemon/led_status.hpp"

namespace gyrod::daemon {

void show_status(LedController& leds, const LedInputs& in, std::chrono::milliseconds now) {
  leds.set_pattern(Led::heartbeat, patterns::kHeartbeat, now);
  leds.set_pattern(Led::pointer, in.pointer_seen ? patterns::kOn : patterns::kOff, now);
  const BlinkPattern& converged = !in.measuring                         ? patterns::kOff
                                  : in.fit_state == FitState::converged ? patterns::kOn
                                                                        : patterns::kSlowBlink;
  leds.set_pattern(Led::converged, converged, now);
  const bool error = in.source_state == SourceState::failed || in.journal_failing;
  const BlinkPattern& fault = error                                     ? patterns::kOn
                              : in.source_state == SourceState::waiting ? patterns::kFastBlink
                                                                        : patterns::kOff;
  leds.set_pattern(Led::fault, fault, now);
  (void)leds.update(now);
}

void show_exit(LedController& leds, bool clean, std::chrono::milliseconds now) {
  leds.set_all(false, now);
  if (!clean) {
    leds.set_pattern(Led::fault, patterns::kOn, now);
    (void)leds.update(now);
  }
}

}  // namespace gyrod::daemon
