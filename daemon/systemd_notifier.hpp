#pragma once
// The sd_notify protocol (libsystemd): READY=1, STATUS=..., WATCHDOG=1, STOPPING=1.
// Outside systemd (NOTIFY_SOCKET unset) every call does nothing. An interface, so the
// daemon's use of it is tested with a fake.

#include <chrono>
#include <optional>
#include <string>

namespace gyrod::daemon {

class Notifier {
 public:
  virtual ~Notifier() = default;
  virtual void notify(const std::string& state) = 0;
  /// WatchdogSec= of the unit, if the watchdog is on for this process.
  [[nodiscard]] virtual std::optional<std::chrono::microseconds> watchdog_interval() const = 0;
};

class SystemdNotifier final : public Notifier {
 public:
  void notify(const std::string& state) override;
  [[nodiscard]] std::optional<std::chrono::microseconds> watchdog_interval() const override;
};

/// Feeds the watchdog only while every counter moved since the previous check.
class WatchdogGate {
 public:
  /// `counters` current values; true: ping. The first call only takes a baseline.
  bool should_ping(const std::uint64_t* counters, std::size_t count);
  /// The counters that did not move at the last check (for the log), as a bit mask.
  [[nodiscard]] unsigned stalled_mask() const { return stalled_; }

 private:
  static constexpr std::size_t kMax = 8;
  std::uint64_t previous_[kMax]{};
  bool have_baseline_ = false;
  unsigned stalled_ = 0;
};

}  // namespace gyrod::daemon
