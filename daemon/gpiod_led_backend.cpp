#include "daemon/gpiod_led_backend.hpp"

#include <cerrno>
#include <cstring>
#include <string>

#include <gpiod.h>

#include "core/error.hpp"
#include "daemon/log.hpp"

namespace gyrod::daemon {

void GpiodLedBackend::ChipCloser::operator()(gpiod_chip* chip) const {
  if (chip != nullptr) ::gpiod_chip_close(chip);  // also releases the lines requested from it
}

GpiodLedBackend::GpiodLedBackend(const config::LedConfig& config)
    : chip_(::gpiod_chip_open_lookup(config.chip.c_str())) {
  if (!chip_) {
    throw SystemError("opening gpiochip \"" + config.chip +
                          "\" (leds.chip; gpiodetect lists the chips, and gyrod's "
                          "user needs the gpio group)",
                      errno);
  }
  const std::array<std::optional<unsigned>, kLedCount> offsets{config.heartbeat, config.pointer, config.converged,
                                                               config.fault};
  const int flags = config.active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
  for (std::size_t i = 0; i < kLedCount; ++i) {
    if (!offsets[i]) continue;
    const std::string what = std::string("leds.") + to_string(static_cast<Led>(i)) + " = " +
                             std::to_string(*offsets[i]) + " on " + config.chip;
    gpiod_line* line = ::gpiod_chip_get_line(chip_.get(), *offsets[i]);
    if (line == nullptr) throw SystemError("no GPIO line " + what + " (gpioinfo lists them)", errno);
    if (::gpiod_line_request_output_flags(line, "gyrod", flags, 0) != 0) {
      throw SystemError("requesting GPIO line " + what + " as an output (is it used by something else?)", errno);
    }
    lines_[i] = line;
  }
  log::info("status LEDs on %s%s", config.chip.c_str(), config.active_low ? " (active low)" : "");
}

GpiodLedBackend::~GpiodLedBackend() = default;

void GpiodLedBackend::set(Led led, bool lit) {
  gpiod_line* line = lines_[static_cast<std::size_t>(led)];
  if (line == nullptr) return;
  if (::gpiod_line_set_value(line, lit ? 1 : 0) != 0 && !failed_) {
    failed_ = true;  // an LED is not worth a log line per blink
    log::warning("setting the %s LED failed: %s", to_string(led), std::strerror(errno));
  }
}

}  // namespace gyrod::daemon
