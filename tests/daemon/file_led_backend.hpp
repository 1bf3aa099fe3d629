#pragma once
// TEST ONLY: LEDs that append their levels to a file, one line per change,
// "heartbeat=0 pointer=1 converged=0 fault=0", so a test can read what the box's GPIO
// lines would have shown, also after gyrod has exited.

#include <array>
#include <cstdio>

#include <fcntl.h>
#include <unistd.h>

#include "capture/unique_fd.hpp"
#include "daemon/led_controller.hpp"

namespace gyrod::daemon::testing {

class FileLedBackend final : public LedBackend {
 public:
  explicit FileLedBackend(const char* path) : fd_(::open(path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644)) {}
  void set(Led led, bool lit) override {
    levels_[static_cast<std::size_t>(led)] = lit;
    char line[96];
    const int n = std::snprintf(line, sizeof line, "heartbeat=%d pointer=%d converged=%d fault=%d\n", levels_[0],
                                levels_[1], levels_[2], levels_[3]);
    if (fd_.valid() && n > 0) {
      [[maybe_unused]] const ssize_t written = ::write(fd_.get(), line, static_cast<std::size_t>(n));
    }
  }

 private:
  capture::UniqueFd fd_;
  std::array<int, kLedCount> levels_{};
};

}  // namespace gyrod::daemon::testing
