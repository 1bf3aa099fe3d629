#pragma once
// The total station's thread (docs/total-station.md): it owns the GeoCOM link
// (link/), keeps it connected as the capture keeps its camera (reopened by name with a
// backoff after an unplug), and takes the readings the processing thread asks for:
// alpha_s at START and at STOP of a gyro measurement (several readings averaged), z for
// TARGET, and the circle at `tracking_rate_hz` while a tracking run lasts. The
// processing thread never waits for it: jobs go in and outcomes come back through
// lock-free handoffs (daemon/handoff.hpp), and an instrument that takes a second to
// answer delays nothing but its own reading.
//
// With `device = "sim"` the link makes a simulated instrument on a pty of its own
// (link/simulated_station.hpp) whose alidade stays at `kSimulatedSettingGon`: gyrod's
// built-in simulator then shows a complete session without hardware.

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "capture/unique_fd.hpp"
#include "config/config.hpp"
#include "daemon/events.hpp"
#include "daemon/handoff.hpp"
#include "daemon/records.hpp"
#include "daemon/total_station_status.hpp"

namespace gyrod::daemon {

/// The simulated instrument's alidade direction (device "sim"), gon.
inline constexpr double kSimulatedSettingGon = 307.0987;

enum class LinkJobKind {
  setting,         ///< alpha_s of a gyro measurement (`phase` "START" or "STOP")
  target,          ///< z of a gyro measurement (TARGET)
  tracking_start,  ///< read the circle from now on for measurement `id`
  tracking_stop,
};

struct LinkJob {
  LinkJobKind kind = LinkJobKind::setting;
  MeasurementId id;
  const char* phase = "";
  ClientId client = 0;  ///< TARGET's requester
  std::string tag;
};

struct LinkOutcome {
  LinkJobKind kind = LinkJobKind::setting;  ///< setting, target, or tracking_start for one tracking reading
  MeasurementId id;
  const char* phase = "";
  ClientId client = 0;
  std::string tag;
  std::optional<Reading> value_gon;  ///< setting, target: the mean and its sigma
  int readings = 0;                  ///< how many were averaged
  std::string note;                  ///< e.g. the alidade turned between START and STOP
  std::string problem;               ///< why there is no value
  double hz_gon = 0.0;               ///< a tracking reading
  std::chrono::steady_clock::time_point taken_at{};
};

class TotalStationLink {
 public:
  /// Starts the thread. Throws InputError for settings the link cannot use, SystemError
  /// when the simulated instrument cannot be made. A missing port is not an error (a state).
  TotalStationLink(const config::Config& config, TotalStationStatusBoard& board);
  /// Stops the thread (after the call in progress: at most 3 reply timeouts) and closes the port.
  ~TotalStationLink();
  TotalStationLink(const TotalStationLink&) = delete;
  TotalStationLink& operator=(const TotalStationLink&) = delete;

  /// The processing thread's side: never block.
  void submit(LinkJob job) { jobs_.push(std::move(job)); }
  bool poll(LinkOutcome& out) { return outcomes_.try_pop(out); }
  /// The link answers now (any thread).
  [[nodiscard]] bool connected() const { return connected_.load(std::memory_order_relaxed); }

 private:
  struct Worker;
  void run();

  std::atomic<bool> stop_{false};  ///< before worker_, which reads it
  std::unique_ptr<Worker> worker_;
  Handoff<LinkJob> jobs_;
  Handoff<LinkOutcome> outcomes_;
  capture::UniqueFd stop_fd_;
  std::atomic<bool> connected_{false};
  std::thread thread_;
};

}  // namespace gyrod::daemon
