#pragma once
// gyrod's daemon: the threads and their order. Main thread: signals, LEDs, sd_notify
// (READY, STATUS, WATCHDOG, STOPPING). Processing thread: ProcessingLoop. Socket
// thread: SocketServer (not with --stdout). Journal thread: Journal. The pipeline
// brings its own capture thread.
//
// Start: journal recovery (gyrod says what it recovered), journal, socket, pipeline,
// processing, READY=1. Stop (SIGTERM/SIGINT, end of a replay, a failure): STOPPING=1,
// the running measurement ends with a SUMMARY, clients get what is queued (<= 1 s), the
// journal is synced, the LEDs go to their exit state. SIGHUP is logged and ignored:
// gyrod does not reload its config (restart it).

#include <atomic>
#include <memory>

#include "capture/unique_fd.hpp"
#include "config/config.hpp"
#include "daemon/daemon_stats.hpp"
#include "daemon/led_controller.hpp"
#include "daemon/pipeline.hpp"
#include "daemon/systemd_notifier.hpp"

namespace gyrod::daemon {

struct DaemonOptions {
  config::Config config;
  bool stdout_mode = false;  ///< records to stdout, no socket
  bool journal = true;
};

class Daemon {
 public:
  Daemon(DaemonOptions options, std::unique_ptr<Pipeline> pipeline, std::unique_ptr<LedBackend> leds,
         Notifier& notifier);
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  /// Runs until the stream ends, request_stop() or SIGTERM/SIGINT on `signal_fd` (a
  /// signalfd; -1: none). Returns the exit status: 0 after a clean end, 1 after a
  /// failure (logged). Throws (InputError, SystemError) only if gyrod cannot start.
  int run(int signal_fd = -1);
  /// From any thread.
  void request_stop();

  [[nodiscard]] const DaemonStats& stats() const { return stats_; }

 private:
  int run_threads(int signal_fd);

  DaemonOptions options_;
  std::unique_ptr<Pipeline> pipeline_;
  std::unique_ptr<LedBackend> led_backend_;
  LedController leds_;
  Notifier& notifier_;
  DaemonStats stats_;
  Heartbeat heartbeat_;
  capture::UniqueFd wake_;
  std::atomic<bool> stop_requested_{false};
};

}  // namespace gyrod::daemon
