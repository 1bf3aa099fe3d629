#pragma once
// Blink patterns as data (docs/leds.md): a repeating sequence of on/off durations
// starting with "on", or a steady level. The kernel's heartbeat trigger is the model
// for the alive LED: two 70 ms pulses, then a pause, 1260 ms in all.

#include <array>
#include <chrono>
#include <cstdint>
#include <string_view>

namespace gyrod::daemon {

struct BlinkPattern {
  static constexpr std::size_t kMaxSteps = 8;
  std::string_view name;
  bool steady_level = false;                        ///< the level when there are no steps
  std::array<std::uint16_t, kMaxSteps> steps_ms{};  ///< on, off, on, off, ... (ms)
  std::uint8_t step_count = 0;                      ///< 0: steady

  /// The level `since_start` after the pattern began.
  [[nodiscard]] bool level_at(std::chrono::milliseconds since_start) const;
  /// Time after `since_start` until the level next changes; max() for a steady pattern.
  [[nodiscard]] std::chrono::milliseconds until_change(std::chrono::milliseconds since_start) const;
  [[nodiscard]] std::chrono::milliseconds period() const;

  bool operator==(const BlinkPattern& other) const { return name == other.name; }
};

namespace patterns {
inline constexpr BlinkPattern kOff{"off", false, {}, 0};
inline constexpr BlinkPattern kOn{"on", true, {}, 0};
/// Alive: like the kernel's heartbeat LED trigger at rest.
inline constexpr BlinkPattern kHeartbeat{"heartbeat", false, {70, 245, 70, 875}, 4};
/// Working towards something (measuring, not converged yet).
inline constexpr BlinkPattern kSlowBlink{"slow-blink", false, {500, 500}, 2};
/// Attention, recoverable (camera lost, being reopened).
inline constexpr BlinkPattern kFastBlink{"fast-blink", false, {100, 100}, 2};
}  // namespace patterns

}  // namespace gyrod::daemon
