#pragma once
// What STATUS says about the total station (docs/protocol.md, `total_station`): written
// by the link's thread when it changes, read by the socket thread for STATUS. A mutex,
// not atomics: it holds text, and neither side is the real-time path.

#include <mutex>
#include <string>

namespace gyrod::daemon {

struct TotalStationStatus {
  std::string state = "off";  ///< "off" | "connected" | "disconnected"
  std::string reason;         ///< disconnected: why (the port, the fix); else empty
  std::string instrument;     ///< connected: e.g. "TS30 364100"; else empty
  double reading_sigma_gon = 0.0;

  bool operator==(const TotalStationStatus&) const = default;
};

class TotalStationStatusBoard {
 public:
  void set(TotalStationStatus status) {
    const std::lock_guard lock(mutex_);
    status_ = std::move(status);
  }
  [[nodiscard]] TotalStationStatus get() const {
    const std::lock_guard lock(mutex_);
    return status_;
  }

 private:
  mutable std::mutex mutex_;
  TotalStationStatus status_;
};

}  // namespace gyrod::daemon
