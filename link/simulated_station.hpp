#pragma once
// A simulated GeoCOM total station on a pseudo-terminal, for tests, benches and demos:
// gyrod's real serial code (termios, poll, read, write) talks to it through the kernel
// exactly as to a USB-serial adapter. It answers COM_NullProc, TMC_GetAngle5 (Hz from an
// Alidade plus white reading noise; V fixed), CSV_GetInstrumentName/_No/_DeviceConfig
// and, when the alidade is motorised, MOT_StartController/_SetVelocity/_StopController,
// each after a latency drawn uniformly from [latency_min_s, latency_max_s] (the angle
// is taken halfway, as an instrument measures between request and reply), and injects
// the faults of its StationFaults.
//
// The port is reached by a stable name, `directory/link_name`, a symlink to the current
// /dev/pts/N (as udev's /dev/serial/by-id links are). An unplug closes the pty (the
// client's reads fail with EIO, poll says POLLHUP) and removes the link (open: ENOENT);
// a replug makes a new pty and a new link, so the client must reopen by name, as after
// replugging a USB adapter.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "capture/log.hpp"
#include "capture/unique_fd.hpp"
#include "link/alidade.hpp"
#include "link/geocom_codec.hpp"
#include "link/station_faults.hpp"

namespace gyrod::link {

struct StationSimSettings {
  std::string directory;  ///< where the stable name lives (required; a temp dir in tests)
  std::string link_name = "geocom-sim";
  double latency_min_s = 0.05;
  double latency_max_s = 0.15;
  double late_delay_s = 1.5;   ///< a late reply's delay (beyond the client's timeout)
  double noise_gon = 0.00015;  ///< sigma of the white noise of one reading
  double v_gon = 100.0;        ///< the zenith angle returned (telescope horizontal)
  std::string name = "TS30";
  int precision_class = 300;  ///< TPS_CLASS_TX30: 0.5"
  long long serial = 364100;
  std::uint64_t seed = 1;
  StationFaults faults;
  capture::LogSink log;
};

struct StationSimStats {
  std::uint64_t requests = 0;  ///< request lines received
  std::uint64_t replies = 0;   ///< replies written (late ones included)
  std::uint64_t timeouts = 0;  ///< requests swallowed
  std::uint64_t garbage = 0;
  std::uint64_t busy = 0;
  std::uint64_t errors = 0;
  std::uint64_t late = 0;
  std::uint64_t warnings = 0;
  std::uint64_t unplugs = 0;
  std::uint64_t bad_requests = 0;  ///< lines that were not requests (ignored)
  std::uint64_t angle_readings = 0;
};

class SimulatedStation {
 public:
  /// Opens the pty and starts the instrument's thread. Throws SystemError when the pty or
  /// the link cannot be made, InputError for bad settings.
  SimulatedStation(StationSimSettings settings, Alidade& alidade);
  ~SimulatedStation();
  SimulatedStation(const SimulatedStation&) = delete;
  SimulatedStation& operator=(const SimulatedStation&) = delete;

  /// The stable name to open (directory/link_name).
  [[nodiscard]] const std::string& path() const { return path_; }

  /// From any thread: the port disappears (back after `seconds`; 0: until replug()).
  void unplug(double seconds = 0.0);
  void replug();
  [[nodiscard]] bool plugged() const { return plugged_.load(); }
  /// From any thread: the faults from the next request on (unplugs keep their counts).
  void set_faults(const StationFaults& faults);
  [[nodiscard]] StationSimStats stats() const;
  /// The true Hz the latest reading was taken from (before noise), gon.
  [[nodiscard]] double last_true_hz_gon() const { return last_true_hz_gon_.load(); }

 private:
  struct Pending;
  void run();
  void open_pty();
  void close_pty();
  void on_request(const std::string& line, Clock::time_point now);
  void answer(const geocom::Request& request, const std::string& fault, Clock::time_point measured_at,
              Clock::time_point reply_at);
  [[nodiscard]] std::string garbage_reply(const geocom::Request& request);
  void wake();

  StationSimSettings settings_;
  std::mutex faults_mutex_;  ///< guards settings_.faults against set_faults()
  Alidade& alidade_;
  std::string path_;
  capture::UniqueFd master_;
  capture::UniqueFd slave_;  ///< held open so the pty stays up between the client's opens
  capture::UniqueFd wake_;
  geocom::LineAssembler lines_;
  std::mt19937_64 random_;
  std::vector<Pending> pending_;
  bool controller_on_ = false;
  std::size_t next_unplug_ = 0;
  Clock::time_point replug_at_{};
  bool replug_due_ = false;

  std::atomic<bool> stop_{false};
  std::atomic<bool> plugged_{false};
  std::atomic<int> unplug_request_ms_{-1};  ///< -1: none; 0: until replug; else ms
  std::atomic<bool> replug_request_{false};
  std::atomic<double> last_true_hz_gon_{0.0};
  struct Counters;
  std::unique_ptr<Counters> counters_;
  std::thread thread_;
};

}  // namespace gyrod::link
