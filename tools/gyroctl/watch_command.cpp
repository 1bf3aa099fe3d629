// gyroctl watch [--lines | --json]: the live view of gyrod's measurement (docs/protocol.md,
// WATCH and HISTORY). It starts with gyrod's own history of the running measurement, so
// a watch started mid-measurement sees the whole swing, and reconnects when gyrod
// restarts.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <memory>
#include <optional>

#include <poll.h>
#include <unistd.h>

#include "core/error.hpp"
#include "tools/gyroctl/command_support.hpp"
#include "tools/gyroctl/gyrod_client.hpp"
#include "tools/gyroctl/interrupt_signals.hpp"
#include "tools/gyroctl/subcommands.hpp"
#include "tools/gyroctl/terminal_screen.hpp"
#include "tools/gyroctl/watch_view.hpp"

namespace gyrod::tools::gyroctl {

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

struct WatchOptions {
  std::string socket;
  bool lines = false;
  bool json = false;
  bool no_reconnect = false;
  std::optional<std::int64_t> decimate;
  std::optional<std::int64_t> count;
};

constexpr auto kRedraw = std::chrono::milliseconds(250);    // at most 4 screens a second
constexpr auto kHistoryRefresh = std::chrono::seconds(15);  // a fresh fitted curve for the trace
constexpr auto kReconnectInterval = std::chrono::seconds(1);
constexpr std::int64_t kHistoryPoints = 512;

std::string clock_text() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char text[16];
  std::strftime(text, sizeof text, "%H:%M:%S", &tm);
  return text;
}

enum class Ended { interrupted, count_reached, gyrod_gone };

class Watcher {
 public:
  Watcher(const WatchOptions& o, InterruptSignals& signals)
      : o_(o), signals_(signals), json_mode_(o.json), line_mode_(!o.json && (o.lines || ::isatty(STDOUT_FILENO) == 0)) {
    if (!json_mode_ && !line_mode_) screen_.emplace(STDOUT_FILENO);
  }

  /// One connection: until Ctrl-C, --count, or gyrod goes away.
  Ended run(GyrodClient& client) {
    client.set_interrupt_fd(signals_.fd());
    print_raw(client.version());
    const json status = client.request({{"class", "STATUS"}}, "STATUS");
    print_raw(status);
    model_.source = status.value("source", "");
    model_.running.reset();
    if (status.contains("measurement")) {
      model_.running = json{{"class", "MEASUREMENT"},
                            {"event", "started"},
                            {"id", status.at("measurement")},
                            {"kind", status.value("kind", "")},
                            {"started", status.value("started", "")}};
      request_history(client);
    }
    // Records wanted per second: one line a second, or a few screens a second.
    wanted_per_s_ = line_mode_ || json_mode_ ? 1.0 : 4.0;
    const double fps = status.value("fps", 0.0);
    decimate_ = o_.decimate.value_or(fps > 0 ? std::max<std::int64_t>(1, std::llround(fps / wanted_per_s_))
                                             : (screen_ ? 6 : 25));
    print_raw(client.request({{"class", "WATCH"}, {"decimate", decimate_}}, "WATCH"));

    std::int64_t window_frames = 0;
    auto window_start = Clock::now();
    auto last_draw = Clock::now() - kRedraw;
    auto last_history = Clock::now();
    bool dirty = true;
    for (;;) {
      json r;
      const GyrodClient::Read got = client.read(r, std::chrono::milliseconds(100));
      if (got == GyrodClient::Read::interrupted) {
        signals_.take();
        say("stopped watching at " + clock_text() + " (gyrod goes on)");
        return Ended::interrupted;
      }
      if (got == GyrodClient::Read::closed) return Ended::gyrod_gone;
      if (got == GyrodClient::Read::record) {
        print_raw(r);
        model_.take(r, now_s());
        dirty = true;
        if (line_mode_) {
          const std::string line = render_watch_line(r);
          if (!line.empty()) std::cout << line << std::endl;
        }
        const std::string cls = r.value("class", "");
        if (cls == "MEASUREMENT" && r.value("event", "") == "started") last_history = Clock::now();
        if (cls == "FRAME") {
          ++frames_;
          ++window_frames;
          if (o_.count && frames_ >= *o_.count) {
            redraw();
            return Ended::count_reached;
          }
        }
      }
      const auto now = Clock::now();
      if (screen_ && model_.running && now - last_history >= kHistoryRefresh) {
        request_history(client, /*wait=*/false);
        last_history = now;
      }
      if (screen_ && dirty && now - last_draw >= kRedraw) {
        redraw();
        last_draw = now;
        dirty = false;
      }
      // Keep the record rate near what a reader takes, whatever the frame rate does.
      const double window_s = std::chrono::duration<double>(now - window_start).count();
      if (!o_.decimate && window_s >= 3.0) {
        const double rate = static_cast<double>(window_frames) / window_s;
        std::int64_t next = decimate_;
        if (rate > 2.0 * wanted_per_s_) {
          next = std::llround(static_cast<double>(decimate_) * rate / wanted_per_s_);
        } else if (rate > 0 && rate < wanted_per_s_ / 3.0 && decimate_ > 1) {
          next = std::max<std::int64_t>(1, std::llround(static_cast<double>(decimate_) * rate / wanted_per_s_));
        }
        next = std::clamp<std::int64_t>(next, 1, 100000);
        if (next != decimate_) {
          decimate_ = next;
          client.send({{"class", "WATCH"}, {"decimate", decimate_}, {"tag", client.next_tag()}});
        }
        window_frames = 0;
        window_start = now;
      }
    }
  }

  void say(const std::string& text) {
    if (screen_) {
      redraw();
      screen_->print_below(text + "\n");
    } else {
      std::cerr << text << '\n';
    }
  }

 private:
  void request_history(GyrodClient& client, bool wait = true) {
    const json request = {{"class", "HISTORY"}, {"points", kHistoryPoints}};
    if (!wait) {  // the reply comes with the stream and is taken there
      json tagged = request;
      tagged["tag"] = client.next_tag();
      client.send(tagged);
      return;
    }
    try {
      const json history = client.request(request, "HISTORY");
      print_raw(history);
      model_.take(history, now_s());
    } catch (const GyrodError&) {
      // An older gyrod without HISTORY: the trace starts now instead.
    }
  }

  void print_raw(const json& record) {
    if (!json_mode_) return;
    json shown = record;
    shown.erase("tag");
    std::cout << shown.dump() << std::endl;
  }

  void redraw() {
    if (screen_) {
      screen_->draw(render_watch_screen(
          model_, {screen_->width(), screen_->height(), TerminalScreen::colour_wanted(STDOUT_FILENO)}));
    }
  }

  double now_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  const WatchOptions& o_;
  InterruptSignals& signals_;
  bool json_mode_;
  bool line_mode_;
  std::optional<TerminalScreen> screen_;
  WatchModel model_;
  Clock::time_point start_ = Clock::now();
  double wanted_per_s_ = 1.0;
  std::int64_t decimate_ = 1;
  std::int64_t frames_ = 0;
};

// Waits for gyrod to come back, trying once a second; nullptr after Ctrl-C.
std::unique_ptr<GyrodClient> reconnect(const std::string& path, InterruptSignals& signals) {
  for (;;) {
    pollfd p{signals.fd(), POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(std::chrono::milliseconds(kReconnectInterval).count())) > 0) {
      signals.take();
      return nullptr;
    }
    try {
      return std::make_unique<GyrodClient>(path);
    } catch (const SystemError&) {
      // not back yet
    }
  }
}

int run_watch(const WatchOptions& o) {
  InterruptSignals signals;
  const std::string path = resolve_socket_path(o.socket);
  auto client = std::make_unique<GyrodClient>(path);  // the first connection's failure is the user's to see
  Watcher watcher(o, signals);
  for (;;) {
    const Ended ended = watcher.run(*client);
    if (ended != Ended::gyrod_gone) return 0;
    client.reset();
    if (o.no_reconnect) {
      watcher.say("gyrod went away at " + clock_text() +
                  " (it stopped or restarted: systemctl status gyrod); the values above are the last it sent");
      return kExitFailure;
    }
    watcher.say("gyrod went away at " + clock_text() + "; waiting for it to come back (Ctrl-C quits)");
    client = reconnect(path, signals);
    if (!client) {
      watcher.say("stopped watching at " + clock_text());
      return 0;
    }
    watcher.say("gyrod is back at " + clock_text());
  }
}

}  // namespace

void add_watch_command(CLI::App& app) {
  auto o = std::make_shared<WatchOptions>();
  CLI::App* watch = app.add_subcommand(
      "watch",
      "The live view of the measurement, to read at a glance: the fit's state in words (\"converged: you may\n"
      "stop\"), the pointer position, the running mean ± sigma, frequency and period, the time until the mean\n"
      "reaches the target sigma, frames lost, and a trace of the swing with the fitted curve and a time axis,\n"
      "from gyrod's own history of the measurement (a watch started late sees the whole swing). Redrawn in place\n"
      "a few times a second; fits a 40-column phone terminal. One line per update when stdout is not a terminal\n"
      "(or with --lines); gyrod's records as they come with --json. Waits for gyrod and reconnects when it\n"
      "restarts. Ctrl-C quits; gyrod goes on.");
  watch->add_flag("--lines", o->lines,
                  "One line per update instead of the screen (for logs, serial consoles, scripts)");
  watch
      ->add_flag("--json", o->json,
                 "gyrod's records as they come, one JSON object per line (VERSION, STATUS, HISTORY, WATCH, FRAME, "
                 "MEASUREMENT, SUMMARY, ...), like gpspipe -w")
      ->excludes("--lines");
  watch
      ->add_option("--decimate", o->decimate,
                   "Take every N-th frame (default: about 4 a second on the screen, 1 a second with --lines/--json)")
      ->check(CLI::Range(1, 100000));
  watch->add_option("--count", o->count, "Quit after N frames")->check(CLI::PositiveNumber);
  watch->add_flag("--no-reconnect", o->no_reconnect, "Exit 1 when gyrod goes away instead of waiting for it");
  add_socket_option(watch, o->socket);
  watch->footer(
      "Examples:\n"
      "  gyroctl watch\n"
      "  gyroctl watch --lines | tee watch.log\n"
      "  gyroctl watch --lines --decimate 25 --count 60     # one line a second for a minute at 25 fps\n"
      "  gyroctl watch --json | jq -c 'select(.class==\"FRAME\") | [.t, .mean, .mean_sigma]'\n"
      "Exit status: 0 after Ctrl-C or --count, 1 if gyrod cannot be reached (or went away, with --no-reconnect).");
  watch->callback([o] { exit_with(guarded("watch", [&] { return run_watch(*o); })); });
}

}  // namespace gyrod::tools::gyroctl
