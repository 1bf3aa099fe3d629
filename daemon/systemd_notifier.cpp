#include "daemon/systemd_notifier.hpp"

#include <algorithm>

#include <systemd/sd-daemon.h>

namespace gyrod::daemon {

void SystemdNotifier::notify(const std::string& state) {
  (void)::sd_notify(0, state.c_str());
}

std::optional<std::chrono::microseconds> SystemdNotifier::watchdog_interval() const {
  std::uint64_t usec = 0;
  if (::sd_watchdog_enabled(0, &usec) <= 0 || usec == 0) return std::nullopt;
  return std::chrono::microseconds(usec);
}

bool WatchdogGate::should_ping(const std::uint64_t* counters, std::size_t count) {
  count = std::min(count, kMax);
  stalled_ = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (!have_baseline_ || counters[i] == previous_[i]) stalled_ |= 1u << i;
    previous_[i] = counters[i];
  }
  const bool first = !have_baseline_;
  have_baseline_ = true;
  if (first) stalled_ = 0;
  return !first && stalled_ == 0;
}

}  // namespace gyrod::daemon
