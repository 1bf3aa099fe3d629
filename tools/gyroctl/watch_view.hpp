#pragma once
// What `gyroctl watch` shows: a model fed with gyrod's records (FRAME, MEASUREMENT,
// SUMMARY, EVENT, DROPPED, HISTORY) and two renderings of it: the full screen a surveyor
// reads at a glance (state in words first and why, position, mean ± σ, frequency and
// period, time to the target σ, frames lost, the fit's last event, a trace of the swing
// with its fitted curve and a time axis; below 60 columns a narrow layout for a phone),
// and one line per record for a dumb terminal, a log or a script (--lines). Pure
// functions of the model: testable.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/gyroctl/trace_plot.hpp"

namespace gyrod::tools::gyroctl {

struct WatchModel {
  std::string source;                     ///< STATUS `source`
  std::optional<nlohmann::json> frame;    ///< the latest FRAME
  std::optional<nlohmann::json> running;  ///< MEASUREMENT of the running measurement
  std::optional<nlohmann::json> summary;  ///< the last SUMMARY
  std::optional<nlohmann::json> event;    ///< the last EVENT of the running measurement (the fit's)
  std::int64_t records_dropped = 0;       ///< DROPPED: records gyrod could not send us
  TracePlot trace;
  std::optional<nlohmann::json> curve;  ///< HISTORY `model` of the running measurement: the fitted curve
  double idle_clock_s = 0.0;            ///< time base for frames without `t` (no measurement): the caller's clock

  /// Takes one record; `now_s` is the caller's monotonic clock (for frames without `t`).
  /// A HISTORY record replaces the trace with gyrod's own history of the measurement.
  void take(const nlohmann::json& record, double now_s);
};

/// The fitted main term b + d t + A e^{lam t} cos(w t + phi) of a HISTORY `model`.
[[nodiscard]] double curve_at(const nlohmann::json& model, double t_s);

struct ScreenStyle {
  int width = 80;
  int height = 24;
  bool color = true;
};

/// The screen, one string per line, at most `style.width` visible characters each
/// (colour escapes come on top when style.color).
[[nodiscard]] std::vector<std::string> render_watch_screen(const WatchModel& model, const ScreenStyle& style);

/// One line for --lines: a FRAME's values, or a MEASUREMENT's / SUMMARY's event;
/// empty for records that say nothing to a reader.
[[nodiscard]] std::string render_watch_line(const nlohmann::json& record);

}  // namespace gyrod::tools::gyroctl
