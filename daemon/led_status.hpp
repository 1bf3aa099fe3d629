#pragma once
// What the LEDs show (docs/leds.md), as a pure function of the daemon's state:
//   heartbeat  heartbeat pattern while gyrod runs; dark or frozen: gyrod is not running
//   pointer    on while the pointer was seen in the last 0.5 s; off when it is not
//   converged  off: no measurement; slow blink: measuring; on: sigma of the mean
//              reached fit.target_sigma_incr, "you may stop"
//   fault      off: fine; fast blink: camera lost, being reopened; on: an error that
//              needs someone (source failed, journal failing)
// Exit states: a clean exit (SIGTERM, end of a replay) turns every LED off; an exit
// on an error leaves only the fault LED on.

#include <chrono>

#include "daemon/daemon_stats.hpp"
#include "daemon/led_controller.hpp"
#include "daemon/records.hpp"

namespace gyrod::daemon {

struct LedInputs {
  bool pointer_seen = false;  ///< in the last 0.5 s
  bool measuring = false;
  FitState fit_state = FitState::idle;
  SourceState source_state = SourceState::starting;
  bool journal_failing = false;
};

inline constexpr std::chrono::milliseconds kPointerSeenWindow{500};

void show_status(LedController& leds, const LedInputs& in, std::chrono::milliseconds now);
/// The exit states above.
void show_exit(LedController& leds, bool clean, std::chrono::milliseconds now);

}  // namespace gyrod::daemon
