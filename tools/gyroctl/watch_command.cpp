// gyroctl watch [--lines]: the live view of gyrod's measurement (docs/protocol.md, WATCH).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <memory>
#include <optional>

#include <unistd.h>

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
  std::optional<std::int64_t> decimate;
  std::optional<std::int64_t> count;
};

constexpr auto kRedraw = std::chrono::milliseconds(250);  // at most 4 screens a second

std::string clock_text() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char text[16];
  std::strftime(text, sizeof text, "%H:%M:%S", &tm);
  return text;
}

int run_watch(const WatchOptions& o) {
  InterruptSignals signals;
  GyrodClient client(resolve_socket_path(o.socket));
  client.set_interrupt_fd(signals.fd());
  const bool line_mode = o.lines || ::isatty(STDOUT_FILENO) == 0;
  const json status = client.request({{"class", "STATUS"}}, "STATUS");
  // Records wanted per second: one line a second, or a few screens a second.
  const double wanted_per_s = line_mode ? 1.0 : 4.0;
  const double fps = status.value("fps", 0.0);
  std::int64_t decimate =
      o.decimate.value_or(fps > 0 ? std::max<std::int64_t>(1, std::llround(fps / wanted_per_s)) : (line_mode ? 25 : 6));
  client.request({{"class", "WATCH"}, {"decimate", decimate}}, "WATCH");

  const auto start = Clock::now();
  const auto now_s = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  WatchModel model;
  model.source = status.value("source", "");
  if (status.contains("measurement")) {
    model.running = json{{"class", "MEASUREMENT"},
                         {"event", "started"},
                         {"id", status.at("measurement")},
                         {"kind", status.value("kind", "")},
                         {"started", status.value("started", "")}};
  }
  std::optional<TerminalScreen> screen;
  if (!line_mode) screen.emplace(STDOUT_FILENO);
  const auto redraw = [&] {
    if (screen) {
      screen->draw(render_watch_screen(
          model, {screen->width(), screen->height(), TerminalScreen::colour_wanted(STDOUT_FILENO)}));
    }
  };
  const auto say = [&](const std::string& text) {
    if (screen) {
      redraw();
      screen->print_below(text + "\n");
    } else {
      std::cerr << text << '\n';
    }
  };

  std::int64_t frames = 0;
  std::int64_t window_frames = 0;
  auto window_start = Clock::now();
  auto last_draw = Clock::now() - kRedraw;
  bool dirty = true;
  for (;;) {
    json r;
    const GyrodClient::Read got = client.read(r, std::chrono::milliseconds(100));
    if (got == GyrodClient::Read::interrupted) {
      signals.take();
      say("stopped watching at " + clock_text() + " (gyrod goes on)");
      return 0;
    }
    if (got == GyrodClient::Read::closed) {
      say("gyrod went away at " + clock_text() +
          " (it stopped or restarted: systemctl status gyrod); the values above are the last it sent");
      return kExitFailure;
    }
    if (got == GyrodClient::Read::record) {
      model.take(r, now_s());
      dirty = true;
      if (line_mode) {
        const std::string line = render_watch_line(r);
        if (!line.empty()) std::cout << line << std::endl;
      }
      if (r.value("class", "") == "FRAME") {
        ++frames;
        ++window_frames;
        if (o.count && frames >= *o.count) {
          redraw();
          return 0;
        }
      }
    }
    const auto now = Clock::now();
    if (screen && dirty && now - last_draw >= kRedraw) {
      redraw();
      last_draw = now;
      dirty = false;
    }
    // Keep the record rate near what a reader takes, whatever the frame rate does.
    const double window_s = std::chrono::duration<double>(now - window_start).count();
    if (!o.decimate && window_s >= 3.0) {
      const double rate = static_cast<double>(window_frames) / window_s;
      std::int64_t next = decimate;
      if (rate > 2.0 * wanted_per_s) {
        next = std::llround(static_cast<double>(decimate) * rate / wanted_per_s);
      } else if (rate > 0 && rate < wanted_per_s / 3.0 && decimate > 1) {
        next = std::max<std::int64_t>(1, std::llround(static_cast<double>(decimate) * rate / wanted_per_s));
      }
      next = std::clamp<std::int64_t>(next, 1, 100000);
      if (next != decimate) {
        decimate = next;
        client.send({{"class", "WATCH"}, {"decimate", decimate}, {"tag", client.next_tag()}});
      }
      window_frames = 0;
      window_start = now;
    }
  }
}

}  // namespace

void add_watch_command(CLI::App& app) {
  auto o = std::make_shared<WatchOptions>();
  CLI::App* watch = app.add_subcommand(
      "watch",
      "The live view of the measurement, to read at a glance: the fit's state in words (\"converged: you may\n"
      "stop\"), the pointer position, the running mean ± sigma, frequency and period, the time until the mean\n"
      "reaches the target sigma, frames lost, and a trace of the recent swing. Redrawn in place a few times a\n"
      "second; one line per update when stdout is not a terminal (or with --lines). Ctrl-C quits; gyrod goes on.");
  watch->add_flag("--lines", o->lines,
                  "One line per update instead of the screen (for logs, serial consoles, scripts)");
  watch
      ->add_option("--decimate", o->decimate,
                   "Take every N-th frame (default: about 4 a second on the screen, 1 a second with --lines)")
      ->check(CLI::Range(1, 100000));
  watch->add_option("--count", o->count, "Quit after N frames")->check(CLI::PositiveNumber);
  add_socket_option(watch, o->socket);
  watch->footer(
      "Examples:\n"
      "  gyroctl watch\n"
      "  gyroctl watch --lines | tee watch.log\n"
      "  gyroctl watch --lines --decimate 25 --count 60     # one line a second for a minute at 25 fps\n"
      "Exit status: 0 after Ctrl-C or --count, 1 if gyrod went away or cannot be reached.");
  watch->callback([o] { exit_with(guarded("watch", [&] { return run_watch(*o); })); });
}

}  // namespace gyrod::tools::gyroctl
