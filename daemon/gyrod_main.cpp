#include "daemon/gyrod_main.hpp"

#include <cerrno>
#include <cstdio>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>
#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include "capture/unique_fd.hpp"
#include "config/config_loader.hpp"
#include "config/source_uri.hpp"
#include "core/error.hpp"
#include "daemon/daemon.hpp"
#include "daemon/gpiod_led_backend.hpp"
#include "daemon/log.hpp"
#include "daemon/pipeline_settings.hpp"
#include "daemon/protocol.hpp"
#include "daemon/systemd_notifier.hpp"

namespace gyrod::daemon {

namespace {

constexpr const char* kDescription = R"(gyrod: reads a surveying gyroscope's scale display from a webcam, fits the
oscillation live and publishes the mean position and frequency with their sigma.

Runs as a systemd service (gyrod.service) with records on a Unix socket
(socket.path, default /run/gyrod/gyrod.sock; docs/protocol.md), or once over a
recording with the records on stdout:

  gyrod --check-config /etc/gyrod/gyrod.toml     validate a config file, start nothing
  gyrod --config /etc/gyrod/gyrod.toml           the service
  gyrod --config FILE --replay DIR --speed max --stdout
                                                 a recording, as fast as it goes, NDJSON out

Without --config every key has its default (docs/config.md): the simulated gyro.
Exit status: 0 clean end, 1 failure, 2 bad command line or config.)";

struct Options {
  std::string config_path;
  std::string check_path;
  std::string replay;
  std::string speed;
  std::string kind;
  bool to_stdout = false;
  bool journal = false;
  bool verbose = false;
};

std::unique_ptr<LedBackend> default_leds(const config::LedConfig& leds) {
  if (leds.chip.empty()) return std::make_unique<NoLedBackend>();
  try {
    return std::make_unique<GpiodLedBackend>(leds);
  } catch (const SystemError& e) {
    // A status LED is not worth losing a measurement over: run without, loudly.
    log::error("status LEDs off: %s: %s", e.what(), std::strerror(e.error_number()));
    return std::make_unique<NoLedBackend>();
  }
}

// Applies the command line's overrides to the config.
void apply_overrides(const Options& o, config::Config& c) {
  if (!o.replay.empty()) {
    const config::Pacing speed = c.source.speed;
    const std::string faults = c.source.faults;  // a drill applies to the replay too
    c.source = config::parse_source_uri("replay:" + o.replay);
    c.source.speed = speed;
    c.source.faults = faults;
  }
  if (!o.speed.empty()) {
    const config::Pacing pacing = config::parse_pacing(o.speed);
    switch (c.source.kind) {
      case config::SourceConfig::Kind::replay:
        c.source.speed = pacing;
        break;
      case config::SourceConfig::Kind::sim:
        c.sim.speed = pacing;
        break;
      case config::SourceConfig::Kind::v4l2:
        throw InputError("--speed: a camera delivers frames at its own rate; --speed paces replays and the simulator");
    }
  }
  if (!o.kind.empty()) {
    const auto kind = config::measurement_kind_from(o.kind);
    if (!kind) throw InputError("--kind '" + o.kind + "': expected gyro, tape-zero or tracking");
    c.measurement.kind = *kind;
  }
}

int check_config(const std::string& path) {
  try {
    const config::Config c = config::load_config_file(path);
    try {
      check_settings(c);  // what start-up checks too
    } catch (const InputError& e) {
      throw InputError(path + ": " + e.what());
    }
    std::cout << path << ": ok (source " << config::to_uri(c.source) << ", socket " << c.socket.path << ", journal "
              << c.journal.directory << ")\n";
    return 0;
  } catch (const InputError& e) {
    std::cerr << e.what() << '\n';
    return kExitBadInput;
  }
}

// Signals arrive through a signalfd read by the main loop: blocked in every thread,
// so none of them is ever interrupted by a handler.
capture::UniqueFd block_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGHUP);
  if (::pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) throw SystemError("pthread_sigmask", errno);
  ::signal(SIGPIPE, SIG_IGN);  // a vanished reader is an EPIPE to handle, not a death
  capture::UniqueFd fd(::signalfd(-1, &set, SFD_CLOEXEC | SFD_NONBLOCK));
  if (!fd) throw SystemError("signalfd", errno);
  return fd;
}

}  // namespace

int gyrod_main(int argc, char** argv, const GyrodHooks& hooks) {
  log::init();
  CLI::App app(kDescription, "gyrod");
  Options o;
  app.add_option("--config", o.config_path, "TOML config file (config/gyrod.toml lists every key)");
  app.add_option("--check-config", o.check_path, "validate FILE, print the verdict and exit (0: valid)");
  app.add_option("--replay", o.replay,
                 "replay a recording: native recording, image-sequence directory or video file "
                 "(overrides source.uri)");
  app.add_option("--speed", o.speed, "pacing of a replay or the simulator: max, realtime or a factor such as 10");
  app.add_option("--kind", o.kind, "kind of the measurement started automatically: gyro, tape-zero or tracking");
  app.add_flag("--stdout", o.to_stdout,
               "write the NDJSON records to stdout instead of serving the socket; ends "
               "with a SUMMARY when the source ends");
  app.add_flag("--journal", o.journal, "with --stdout: journal the measurement too (the service always does)");
  app.add_flag("-v,--verbose", o.verbose, "log debug messages");
  app.set_version_flag("--version", std::string("gyrod ") + std::string(kRelease) + " (protocol " +
                                        std::to_string(kProtoMajor) + "." + std::to_string(kProtoMinor) + ")");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  if (o.verbose) log::set_threshold(log::Level::debug);
  if (!o.check_path.empty()) return check_config(o.check_path);

  config::Config config;
  try {
    if (!o.config_path.empty()) config = config::load_config_file(o.config_path);
    apply_overrides(o, config);
    try {
      check_settings(config);  // as --check-config does
    } catch (const InputError& e) {
      throw InputError((o.config_path.empty() ? std::string("the default configuration") : o.config_path) + ": " +
                       e.what());
    }
  } catch (const InputError& e) {
    std::cerr << "gyrod: " << e.what() << '\n';
    return kExitBadInput;
  }

  try {
    capture::UniqueFd signals = block_signals();
    std::unique_ptr<Pipeline> pipeline = hooks.make_pipeline(config);
    auto leds = hooks.make_leds ? hooks.make_leds(config.leds) : default_leds(config.leds);
    SystemdNotifier notifier;
    DaemonOptions options{config, o.to_stdout, !o.to_stdout || o.journal};
    Daemon daemon(std::move(options), std::move(pipeline), std::move(leds), notifier);
    return daemon.run(signals.get());
  } catch (const InputError& e) {
    log::error("%s", e.what());
    return kExitBadInput;
  } catch (const SystemError& e) {
    log::error("%s: %s", e.what(), std::strerror(e.error_number()));
    return kExitFailure;
  } catch (const std::exception& e) {
    log::error("%s", e.what());
    return kExitFailure;
  }
}

}  // namespace gyrod::daemon
