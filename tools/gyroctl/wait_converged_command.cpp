// gyroctl wait-converged [--timeout S]: for scripts, like chronyc waitsync: returns when
// the running measurement's mean has reached the target sigma ("you may stop").
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "tools/gyroctl/command_support.hpp"
#include "tools/gyroctl/gyrod_client.hpp"
#include "tools/gyroctl/interrupt_signals.hpp"
#include "tools/gyroctl/record_fields.hpp"
#include "tools/gyroctl/subcommands.hpp"
#include "tools/gyroctl/text_format.hpp"

namespace gyrod::tools::gyroctl {

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// Exit codes beyond the common ones (docs/gyroctl.md).
constexpr int kExitTimeout = 3;
constexpr int kExitNotConverging = 4;
constexpr auto kSilence = std::chrono::seconds(10);  // no frame this long: ask what the source does

struct WaitOptions {
  std::string socket;
  std::optional<double> timeout_s;
  bool quiet = false;
};

std::string converged_text(const json& r) {
  std::string out = "converged: you may stop";
  if (const auto mean = number(r, "mean"))
    out += "; mean " + value_sigma(*mean, number(r, "mean_sigma"), 5, true) + " incr";
  if (const auto t = number(r, "t")) out += " at t " + duration_text(*t);
  return out;
}

int run_wait(const WaitOptions& o) {
  InterruptSignals signals;
  GyrodClient client(resolve_socket_path(o.socket));
  client.set_interrupt_fd(signals.fd());
  const bool has_deadline = o.timeout_s.has_value();
  const Clock::time_point deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                        std::chrono::duration<double>(o.timeout_s.value_or(0.0)));
  const json status = client.request({{"class", "STATUS"}}, "STATUS");
  const auto fault = [&](const json& s) -> std::optional<std::string> {
    const std::string state = text(s, "source_state");
    if (state == "failed") return "gyrod's source failed (gyroctl status; journalctl -u gyrod)";
    if (state == "ended") return "gyrod's source ended (a replay or simulation is over)";
    return std::nullopt;
  };
  if (const auto f = fault(status)) {
    std::cerr << "gyroctl wait-converged: " << *f << '\n';
    return kExitFailure;
  }
  if (!status.contains("measurement")) {
    std::cerr << "gyroctl wait-converged: no measurement is running (start one: gyroctl start KIND)\n";
    return kExitNotConverging;
  }
  const std::string id = text(status, "measurement");
  if (text(status, "state") == "converged") {
    if (!o.quiet) std::cout << id << " " << converged_text(status) << '\n';
    return 0;
  }
  const double fps = status.value("fps", 0.0);
  const std::int64_t decimate = fps > 0 ? std::max<std::int64_t>(1, std::llround(fps / 2.0)) : 12;
  client.request({{"class", "WATCH"}, {"decimate", decimate}}, "WATCH");
  auto last_frame = Clock::now();
  bool said_waiting = false;
  for (;;) {
    auto wait = std::chrono::milliseconds(500);
    if (has_deadline) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() <= 0) {
        std::cerr << "gyroctl wait-converged: " << id << " not converged after " << duration_text(*o.timeout_s)
                  << " (--timeout)\n";
        return kExitTimeout;
      }
      wait = std::min(wait, left);
    }
    json r;
    switch (client.read(r, wait)) {
      case GyrodClient::Read::interrupted:
        signals.take();
        std::cerr << "gyroctl wait-converged: interrupted\n";
        return kExitTimeout;
      case GyrodClient::Read::closed:
        std::cerr << "gyroctl wait-converged: gyrod went away (systemctl status gyrod)\n";
        return kExitFailure;
      case GyrodClient::Read::timeout:
        break;
      case GyrodClient::Read::record: {
        const std::string cls = text(r, "class");
        if (cls == "FRAME") {
          last_frame = Clock::now();
          said_waiting = false;
          if (text(r, "measurement") == id && text(r, "state") == "converged") {
            if (!o.quiet) std::cout << id << " " << converged_text(r) << '\n';
            return 0;
          }
        } else if (cls == "SUMMARY" && text(r, "id") == id) {
          if (text(r, "state") == "converged") {
            if (!o.quiet) std::cout << id << " " << converged_text(r) << " (ended: " << text(r, "end") << ")\n";
            return 0;
          }
          std::cerr << "gyroctl wait-converged: " << id << " ended (" << text(r, "end")
                    << ") before converging: " << state_words(text(r, "state")) << '\n';
          return kExitNotConverging;
        } else if (cls == "STATUS") {
          if (const auto f = fault(r)) {
            std::cerr << "gyroctl wait-converged: " << *f << '\n';
            return kExitFailure;
          }
          if (text(r, "source_state") == "waiting" && !said_waiting) {
            std::cerr << "gyroctl wait-converged: the camera is gone; gyrod waits for it (still waiting)\n";
            said_waiting = true;
          }
        }
        break;
      }
    }
    if (Clock::now() - last_frame > kSilence) {  // no frames: is the source in trouble?
      client.send({{"class", "STATUS"}, {"tag", client.next_tag()}});
      last_frame = Clock::now();
    }
  }
}

}  // namespace

void add_wait_converged_command(CLI::App& app) {
  auto o = std::make_shared<WaitOptions>();
  CLI::App* wait = app.add_subcommand(
      "wait-converged",
      "Wait until the running measurement's mean has reached the target sigma (\"you may stop\", the converged\n"
      "LED), for scripts, like chronyc waitsync. Prints the mean when it has.");
  wait->add_option("--timeout", o->timeout_s, "Give up after S seconds (default: wait as long as it takes)")
      ->check(CLI::PositiveNumber);
  wait->add_flag("-q,--quiet", o->quiet, "Print nothing when converged: the exit status says it");
  add_socket_option(wait, o->socket);
  wait->footer(
      "Examples:\n"
      "  gyroctl start gyro --alpha-s 307.2 && gyroctl wait-converged --timeout 900 && gyroctl stop\n"
      "  gyroctl wait-converged -q || echo \"not converged: exit $?\"\n"
      "Exit status: 0 converged; 1 gyrod cannot be reached, went away, or its source failed; 2 bad arguments;\n"
      "3 --timeout passed (or Ctrl-C); 4 no measurement running, or it ended without converging.");
  wait->callback([o] { exit_with(guarded("wait-converged", [&] { return run_wait(*o); })); });
}

}  // namespace gyrod::tools::gyroctl
