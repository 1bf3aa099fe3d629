#include "daemon/daemon.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <exception>
#include <thread>

#include <poll.h>
#include <signal.h>
#include <sys/eventfd.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include "capture/thread_name.hpp"
#include "core/error.hpp"
#include "daemon/frame_recorder.hpp"
#include "daemon/journal.hpp"
#include "daemon/journal_format.hpp"
#include "daemon/journal_recovery.hpp"
#include "daemon/led_status.hpp"
#include "daemon/log.hpp"
#include "daemon/processing_loop.hpp"
#include "daemon/publisher.hpp"
#include "daemon/recording_metadata.hpp"
#include "daemon/socket_server.hpp"
#include "daemon/state_directory.hpp"
#include "daemon/total_station_link.hpp"

namespace gyrod::daemon {

namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kStatusInterval = std::chrono::seconds(1);
constexpr std::size_t kPublishQueue = 4096;  // ~160 s of frames at 25 fps
constexpr std::size_t kCommandQueue = 256;

std::chrono::milliseconds now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now().time_since_epoch());
}

std::string status_text(const DaemonStats& s, std::uint64_t refused) {
  char text[256];
  std::snprintf(text, sizeof text, "STATUS=%.1f fps, %llu frames lost, %llu not published; %s%s; %llu clients%s",
                s.fps.load(), static_cast<unsigned long long>(s.frames_lost.load()),
                static_cast<unsigned long long>(refused), s.measuring.load() ? "measuring, fit " : "idle",
                s.measuring.load() ? to_string(s.fit_state.load()) : "",
                static_cast<unsigned long long>(s.clients.load()), s.journal_failed.load() ? "; JOURNAL FAILING" : "");
  return text;
}

}  // namespace

Daemon::Daemon(DaemonOptions options, std::unique_ptr<Pipeline> pipeline, std::unique_ptr<LedBackend> leds,
               Notifier& notifier)
    : options_(std::move(options)),
      pipeline_(std::move(pipeline)),
      led_backend_(std::move(leds)),
      leds_(*led_backend_),
      notifier_(notifier),
      wake_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (!wake_) throw SystemError("eventfd", errno);
  // On a stream nobody can send START: the measurement starts with the first frame,
  // so the stream always ends with a SUMMARY.
  if (options_.stdout_mode) options_.config.measurement.autostart = true;
}

Daemon::~Daemon() = default;

void Daemon::request_stop() {
  stop_requested_ = true;
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_.get(), &one, sizeof one);
}

int Daemon::run(int signal_fd) {
  try {
    return run_threads(signal_fd);
  } catch (...) {
    show_exit(leds_, /*clean=*/false, now_ms());  // could not start: the fault LED stays on
    throw;
  }
}

int Daemon::run_threads(int signal_fd) {
  const config::Config& config = options_.config;
  show_status(leds_, LedInputs{}, now_ms());

  // 1. What the journal holds, and what a crash interrupted.
  std::vector<SummaryRecord> results;
  std::unordered_map<std::string, std::int64_t> annotations;
  if (options_.journal) {
    // The state directory is checked before anything in it is read (state_directory.hpp).
    (void)open_state_subdirectory(config.journal.directory, "journal");
    const std::string directory = config.journal.directory + "/journal";
    JournalScan scan = scan_and_recover(directory);
    stats_.recovered = scan.recovered.size();
    if (!scan.recovered.empty()) {
      log::notice("journal: recovered %zu interrupted measurement(s); RESULTS lists them with end \"recovered\"",
                  scan.recovered.size());
    }
    log::info("journal: %zu measurement(s) in %s", scan.results.size(), directory.c_str());
    results = std::move(scan.results);
    annotations = std::move(scan.annotations);
  }

  // 2. The socket (or the stream), 3. the pipeline.
  Handoff<PublishEvent> events(kPublishQueue);
  Handoff<Command> commands(kCommandQueue);
  std::unique_ptr<SocketServer> server;
  std::unique_ptr<Publisher> publisher;
  if (options_.stdout_mode) {
    publisher = std::make_unique<StreamPublisher>(STDOUT_FILENO);
  } else {
    SiteInfo site{config.site.latitude_deg, config.scale.sign, config.site.reading_sigma_gon};
    SocketServerSettings settings{
        config.socket, site, pipeline_->describe_source(), {}, std::chrono::milliseconds(500), std::move(annotations)};
    if (options_.journal)
      settings.journal_directory = config.journal.directory + "/" + std::string(journal::kSubdirectory);
    if (const auto watchdog = notifier_.watchdog_interval()) {
      // The loop must turn at least once per watchdog check, idle or not.
      settings.idle_timeout = std::clamp(std::chrono::duration_cast<std::chrono::milliseconds>(*watchdog / 4),
                                         std::chrono::milliseconds(10), settings.idle_timeout);
    }
    server = std::make_unique<SocketServer>(settings, events, commands, stats_, std::move(results));
    publisher = std::make_unique<SocketPublisher>(events);
  }
  // The journal's thread starts after the socket is bound (which sets the umask briefly).
  std::unique_ptr<Journal> journal;
  if (options_.journal) {
    journal = std::make_unique<Journal>(config.journal.directory,
                                        std::chrono::duration<double>(config.journal.fsync_interval_s), stats_);
  }
  // RECORD and SNAPSHOT write into the state directory, next to the journal.
  std::unique_ptr<FrameRecorder> recorder;
  if (server && options_.journal) {
    RecorderSettings recorder_settings;
    recorder_settings.state_directory = config.journal.directory;
    recorder_settings.header_metadata = [this] {
      return recording_metadata(options_.config, pipeline_->capture_metadata());
    };
    recorder = std::make_unique<FrameRecorder>(std::move(recorder_settings));
    if (!pipeline_->set_frame_tap(recorder.get())) recorder.reset();
  }
  // The total station's thread: before the processing thread, which hands it jobs, and
  // stopped after it (destroyed after `loop`).
  std::unique_ptr<TotalStationLink> total_station;
  if (config.total_station.enabled) {
    total_station = std::make_unique<TotalStationLink>(config, stats_.total_station);
    log::info("total station: %s at %d baud (%s)", config.total_station.device.c_str(), config.total_station.baud,
              config.total_station.protocol.c_str());
  }
  pipeline_->start(heartbeat_);
  log::info("source: %s", pipeline_->describe_source().c_str());

  // 4. The threads.
  ProcessingLoop loop(config, *pipeline_, *publisher, journal.get(), server ? &commands : nullptr, stats_, heartbeat_,
                      recorder.get(), total_station.get());
  std::exception_ptr failure;
  std::atomic<bool> processing_done{false};
  std::thread socket_thread;
  if (server) {
    socket_thread = std::thread([&] {
      capture::name_this_thread("gyrod-socket", log::write_capture);
      try {
        server->run();
      } catch (const std::exception& e) {
        log::error("socket server: %s", e.what());
        request_stop();
      }
    });
  }
  std::thread processing([&] {
    capture::name_this_thread("gyrod-process", log::write_capture);
    try {
      loop.run();
    } catch (...) {
      failure = std::current_exception();
    }
    processing_done = true;
    request_stop();
  });

  // 5. The main thread: signals, LEDs, systemd.
  const auto watchdog = notifier_.watchdog_interval();
  WatchdogGate gate;
  const auto counters = [&] {
    return std::array<std::uint64_t, 3>{heartbeat_.capture.load(), heartbeat_.processing.load(),
                                        server ? stats_.socket_loops.load() : heartbeat_.processing.load()};
  };
  auto values = counters();
  (void)gate.should_ping(values.data(), values.size());  // the baseline
  notifier_.notify("READY=1\n" + status_text(stats_, events.refused()));
  if (watchdog) notifier_.notify("WATCHDOG=1");
  const auto watchdog_check = watchdog ? std::chrono::duration_cast<Clock::duration>(*watchdog / 2) : Clock::duration{};
  auto next_watchdog = Clock::now() + watchdog_check;
  auto next_status = Clock::now() + kStatusInterval;
  auto last_status = Clock::now();
  std::uint64_t last_frames = 0;
  bool watchdog_warned = false;
  auto next_led = now_ms();

  while (!stop_requested_.load()) {
    const auto now = Clock::now();
    auto deadline = std::min(next_status, next_led > now_ms() ? now + (next_led - now_ms()) : now);
    if (watchdog) deadline = std::min(deadline, next_watchdog);
    const auto wait_ms = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now).count();
    pollfd fds[2] = {{wake_.get(), POLLIN, 0}, {signal_fd, POLLIN, 0}};
    const int ready = ::poll(fds, signal_fd >= 0 ? 2 : 1, static_cast<int>(std::clamp<long long>(wait_ms, 0, 1000)));
    if (ready > 0 && (fds[1].revents & POLLIN) != 0) {
      signalfd_siginfo info{};
      if (::read(signal_fd, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
        if (info.ssi_signo == SIGHUP) {
          log::notice("SIGHUP: gyrod does not reload its configuration; restart it to apply changes");
        } else {
          log::notice("signal %u: stopping", info.ssi_signo);
          stop_requested_ = true;
        }
      }
    }
    // LEDs follow the daemon's state.
    const std::int64_t seen = stats_.pointer_seen_ns.load();
    LedInputs in;
    in.pointer_seen = seen >= 0 && Clock::now().time_since_epoch() - Clock::duration(seen) <
                                       std::chrono::duration_cast<Clock::duration>(kPointerSeenWindow);
    in.measuring = stats_.measuring.load();
    in.fit_state = stats_.fit_state.load();
    in.source_state = stats_.source_state.load();
    in.journal_failing = stats_.journal_failed.load();
    show_status(leds_, in, now_ms());
    next_led = std::min(leds_.update(now_ms()), now_ms() + std::chrono::milliseconds(100));

    const auto after = Clock::now();
    if (after >= next_status) {
      const double dt = std::chrono::duration<double>(after - last_status).count();
      const std::uint64_t frames = stats_.frames.load();
      stats_.fps = dt > 0 ? static_cast<double>(frames - last_frames) / dt : 0.0;
      last_frames = frames;
      last_status = after;
      next_status = after + kStatusInterval;
      notifier_.notify(status_text(stats_, events.refused()));
    }
    if (watchdog && after >= next_watchdog) {
      next_watchdog = after + watchdog_check;
      values = counters();
      if (gate.should_ping(values.data(), values.size())) {
        notifier_.notify("WATCHDOG=1");
        watchdog_warned = false;
      } else if (!watchdog_warned) {
        watchdog_warned = true;
        std::string stalled;
        const char* names[] = {"capture", "processing", "socket"};
        for (unsigned i = 0; i < 3; ++i) {
          if ((gate.stalled_mask() & (1u << i)) != 0) stalled += (stalled.empty() ? "" : ", ") + std::string(names[i]);
        }
        log::error("watchdog: %s did not advance; not feeding the watchdog (systemd will restart gyrod)",
                   stalled.c_str());
      }
    }
  }

  // 6. Stop, in order.
  notifier_.notify("STOPPING=1");
  loop.request_stop();
  processing.join();
  pipeline_->processing_finished();  // the frames until the capture stops are not losses
  pipeline_->stop();
  if (server) {
    server->request_stop();
    socket_thread.join();
  }
  journal.reset();  // writes and syncs what is queued
  if (recorder) {
    (void)pipeline_->set_frame_tap(nullptr);
    recorder.reset();  // completes a recording the processing loop could not finish
  }
  publisher.reset();
  bool clean = !loop.publisher_failed();
  if (failure) {
    clean = false;
    try {
      std::rethrow_exception(failure);
    } catch (const std::exception& e) {
      log::error("the pipeline failed: %s", e.what());
    }
  }
  show_exit(leds_, clean, now_ms());
  log::info("stopped%s", clean ? "" : " after a failure");
  return clean ? 0 : 1;
}

}  // namespace gyrod::daemon
