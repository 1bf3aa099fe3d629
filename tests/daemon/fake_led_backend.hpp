#pragma once
// Records every level the LED logic writes, as the box's GPIO lines would see it.

#include <vector>

#include "daemon/led_controller.hpp"

namespace gyrod::daemon::testing {

class FakeLedBackend final : public LedBackend {
 public:
  struct Write {
    Led led;
    bool lit;
  };
  void set(Led led, bool lit) override {
    writes.push_back({led, lit});
    levels[static_cast<std::size_t>(led)] = lit;
  }
  [[nodiscard]] bool lit(Led led) const { return levels[static_cast<std::size_t>(led)]; }

  std::vector<Write> writes;
  std::array<bool, kLedCount> levels{};
};

}  // namespace gyrod::daemon::testing
