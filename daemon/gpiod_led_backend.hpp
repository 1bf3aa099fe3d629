#pragma once
// Status LEDs on GPIO lines through libgpiod's v1 C API (Debian 12 ships 1.6; v2
// changed the API, and a backend for it can sit beside this one). Lines are requested
// as outputs at construction, initially dark, and released when the backend goes
// away; what a line does after release depends on the chip's driver (most keep the
// last level), which is why gyrod sets the exit state before it lets go.

#include <array>
#include <memory>
#include <optional>

#include "config/config.hpp"
#include "daemon/led_controller.hpp"

struct gpiod_chip;
struct gpiod_line;

namespace gyrod::daemon {

class GpiodLedBackend final : public LedBackend {
 public:
  /// Throws SystemError naming the chip or the line (busy, missing, permission).
  explicit GpiodLedBackend(const config::LedConfig& config);
  ~GpiodLedBackend() override;
  GpiodLedBackend(const GpiodLedBackend&) = delete;
  GpiodLedBackend& operator=(const GpiodLedBackend&) = delete;

  void set(Led led, bool lit) override;

 private:
  struct ChipCloser {
    void operator()(gpiod_chip* chip) const;
  };
  std::unique_ptr<gpiod_chip, ChipCloser> chip_;
  std::array<gpiod_line*, kLedCount> lines_{};  ///< owned by chip_; null: LED not fitted
  bool failed_ = false;                         ///< a set failed once (logged once)
};

/// A backend for a box without LEDs (leds.chip = ""): does nothing.
class NoLedBackend final : public LedBackend {
 public:
  void set(Led, bool) override {}
};

}  // namespace gyrod::daemon
