#pragma once
// Drives the status LEDs: each LED follows a BlinkPattern whose phase starts when the
// pattern is set; update(now) applies the levels due at `now` and says when the next
// change is due. Time is passed in (no clock, no sleeping), so the logic is tested
// with a fake clock, and the backend is an interface: libgpiod on the box, a fake in
// tests (a v2 libgpiod backend can follow without touching this).

#include <array>
#include <chrono>
#include <optional>

#include "daemon/led_pattern.hpp"

namespace gyrod::daemon {

enum class Led { heartbeat, pointer, converged, fault };
inline constexpr std::size_t kLedCount = 4;
[[nodiscard]] const char* to_string(Led led);

class LedBackend {
 public:
  virtual ~LedBackend() = default;
  /// Lights or darkens one LED (active-low is the backend's business). Must not throw
  /// for an LED that is not fitted; it just does nothing.
  virtual void set(Led led, bool lit) = 0;
};

class LedController {
 public:
  using Millis = std::chrono::milliseconds;
  explicit LedController(LedBackend& backend);

  /// A changed pattern starts its phase at `now`; setting the same pattern again keeps it.
  void set_pattern(Led led, const BlinkPattern& pattern, Millis now);
  [[nodiscard]] const BlinkPattern& pattern(Led led) const;
  /// Writes every level that changed; returns the time of the next change.
  Millis update(Millis now);
  /// Every LED to `lit` at once, patterns to steady (exit states).
  void set_all(bool lit, Millis now);

 private:
  struct State {
    const BlinkPattern* pattern = &patterns::kOff;
    Millis started{0};
    std::optional<bool> written;  ///< what the backend has; empty: unknown (never written)
  };
  LedBackend& backend_;
  std::array<State, kLedCount> leds_{};
};

}  // namespace gyrod::daemon
