#include "tools/gyroctl/watch_view.hpp"

#include <algorithm>
#include <cmath>

#include "tools/gyroctl/record_fields.hpp"
#include "tools/gyroctl/text_format.hpp"

namespace gyrod::tools::gyroctl {

namespace {

using nlohmann::json;

constexpr const char* kBold = "\x1b[1m";
constexpr const char* kReset = "\x1b[0m";
constexpr const char* kGreen = "\x1b[1;37;42m";  // white on green: readable in the sun
constexpr const char* kYellow = "\x1b[1;30;43m";
constexpr const char* kRed = "\x1b[1;37;41m";

std::string clip(std::string line, int width) {
  // Count code points, not bytes (the text has "±" and "σ").
  int visible = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if ((static_cast<unsigned char>(line[i]) & 0xC0) == 0x80) continue;
    if (++visible > width) {
      line.resize(i);
      break;
    }
  }
  return line;
}

std::string painted(const std::string& line, const char* code, const ScreenStyle& style) {
  const std::string clipped = clip(line, style.width);
  return style.color ? code + clipped + kReset : clipped;
}

std::string position_text(const json& f) {
  if (const auto p = number(f, "position")) {
    std::string s = value_sigma(*p, number(f, "position_sigma"), 4, true) + " incr";
    if (const auto px = number(f, "position_px")) s += "   (" + fixed(*px, 2) + " px)";
    return s;
  }
  const std::string reason = text(f, "reason");
  return "no reading: " + (reason.empty() ? std::string("no pointer") : reason);
}

std::string mean_text(const json& f) {
  const auto mean = number(f, "mean");
  if (!mean) return "-  (not determined yet)";
  return value_sigma(*mean, number(f, "mean_sigma"), 5, true) + " incr";
}

std::string frequency_text(const json& f) {
  const auto omega = number(f, "omega");
  if (!omega || *omega <= 0) return "-";
  std::string s = value_sigma(*omega, number(f, "omega_sigma"), 7) + " rad/s";
  const double period = period_s(*omega);
  std::optional<double> period_sigma;
  if (const auto os = number(f, "omega_sigma")) period_sigma = period * *os / *omega;
  s += "   period " + value_sigma(period, period_sigma, 2) + " s";
  return s;
}

std::string time_to_target_text(const json& f) {
  const std::string state = text(f, "state");
  if (state == "converged") return "reached";
  if (const auto t = number(f, "time_to_target")) return "about " + duration_text(*t);
  if (state == "idle") return "-";
  return "not predictable yet";
}

}  // namespace

void WatchModel::take(const json& record, double now_s) {
  const std::string cls = text(record, "class");
  if (cls == "FRAME") {
    if (const auto t = number(record, "t")) {
      if (const auto p = number(record, "position")) trace.add(*t, *p);
    } else if (const auto p = number(record, "position")) {
      if (frame && frame->contains("t")) trace.clear();  // the measurement ended: back to the idle clock
      trace.add(now_s - idle_clock_s, *p);
    }
    frame = record;
  } else if (cls == "MEASUREMENT") {
    if (text(record, "event") == "started") {
      running = record;
      trace.clear();
      event.reset();
    } else if (running && text(record, "id") == text(*running, "id")) {
      running = record;
    }
  } else if (cls == "SUMMARY") {
    summary = record;
    running.reset();
  } else if (cls == "EVENT") {
    event = record;
  } else if (cls == "DROPPED") {
    if (const auto n = number(record, "records")) records_dropped += static_cast<std::int64_t>(*n);
  }
}

std::vector<std::string> render_watch_screen(const WatchModel& m, const ScreenStyle& style) {
  std::vector<std::string> lines;
  const auto add = [&](const std::string& line) { lines.push_back(clip(line, style.width)); };
  add("gyroctl watch   " + short_source(m.source) + "   (Ctrl-C quits)");
  add("");
  if (!m.frame) {
    add("  waiting for frames from gyrod ... (gyroctl status shows the source's state)");
    return lines;
  }
  const json& f = *m.frame;
  const std::string state = text(f, "state");
  const std::string words = "  " + state_words(state) + "  ";
  if (state == "converged") {
    lines.push_back(painted(words, kGreen, style));
  } else if (state == "estimating") {
    lines.push_back(painted(words, kYellow, style));
  } else if (state == "suspect") {
    lines.push_back(painted(words, kRed, style));
  } else {
    lines.push_back(painted(words, kBold, style));
  }
  // Why, when the state alone does not say it (issue 11: a failed check, the wrong kind).
  if ((state == "suspect" || state == "acquiring") && f.contains("state_reason")) {
    add("  why: " + text(f, "state_reason"));
  }
  add("");
  const std::string position = "  position      " + position_text(f);
  lines.push_back(f.contains("position") ? clip(position, style.width) : painted(position, kRed, style));
  add("  mean          " + mean_text(f));
  add("  frequency     " + frequency_text(f));
  add("  time to σ     " + time_to_target_text(f));
  std::string meas = "  measurement   ";
  if (f.contains("measurement")) {
    meas += text(f, "measurement");
    if (m.running) meas += "  " + text(*m.running, "kind");
    if (const auto t = number(f, "t")) meas += "   t " + duration_text(*t);
    if (const auto lost = number(f, "frames_lost")) meas += "   frames lost " + fixed(*lost, 0);
  } else {
    meas += "none  (gyroctl start gyro --alpha-s GON)";
  }
  add(meas);
  if (const auto shift = number(f, "camera_shift_px"); shift && std::abs(*shift) > 0.3) {
    lines.push_back(painted("  camera moved by " + fixed(*shift, 2) +
                                " px on the display since the start: check the mount, then recalibrate",
                            kRed, style));
  }
  if (m.event && f.contains("measurement")) {
    const json& e = *m.event;
    lines.push_back(painted("  event at t " + duration_text(number(e, "t").value_or(0)) + ": " + text(e, "message"),
                            text(e, "event").ends_with("_end") ? kBold : kRed, style));
  }
  if (m.summary && !f.contains("measurement")) {
    const json& s = *m.summary;
    std::string last = "  last result   " + text(s, "id") + " (" + text(s, "end") + ")";
    if (const auto mean = number(s, "mean")) last += ": mean " + value_sigma(*mean, number(s, "mean_sigma"), 5, true);
    add(last);
  }
  if (m.records_dropped > 0) {
    add("  (" + std::to_string(m.records_dropped) + " records did not reach this terminal in time)");
  }
  // The trace takes what is left of the screen, 3 to 8 rows.
  const int rows = std::min(8, style.height - static_cast<int>(lines.size()) - 3);
  if (rows >= 3 && !m.trace.empty()) {
    double window_s = 120.0;
    if (const auto omega = number(f, "omega"); omega && *omega > 0) {
      window_s = std::clamp(1.25 * period_s(*omega), 20.0, 900.0);
    }
    add("");
    add("  trace of the last " + duration_text(window_s) + " (incr; - - the mean)");
    for (auto& line : m.trace.render(style.width - 2, rows, window_s, number(f, "mean"))) add("  " + line);
  }
  return lines;
}

std::string render_watch_line(const json& r) {
  const std::string cls = text(r, "class");
  if (cls == "FRAME") {
    std::string line;
    if (const auto t = number(r, "t")) {
      line = "t " + fixed(*t, 2) + " s";
    } else {
      line = "seq " + fixed(number(r, "seq").value_or(0), 0);
    }
    line += "  position " + position_text(r);
    if (r.contains("mean")) line += "  mean " + mean_text(r);
    if (const auto omega = number(r, "omega"); omega && *omega > 0) {
      line += "  period " + fixed(period_s(*omega), 2) + " s";
    }
    line += "  " + state_words(text(r, "state"));
    if (text(r, "state") == "suspect") line += " (" + text(r, "state_reason") + ")";
    if (const auto t = number(r, "time_to_target"); t && text(r, "state") != "converged") {
      line += "  target σ in " + duration_text(*t);
    }
    if (const auto lost = number(r, "frames_lost")) line += "  lost " + fixed(*lost, 0);
    return line;
  }
  if (cls == "MEASUREMENT") {
    return "measurement " + text(r, "id") + " (" + text(r, "kind") + ") " + text(r, "event");
  }
  if (cls == "SUMMARY") {
    std::string line = "measurement " + text(r, "id") + " ended (" + text(r, "end") + ")";
    if (const auto mean = number(r, "mean"))
      line += ": mean " + value_sigma(*mean, number(r, "mean_sigma"), 5, true) + " incr";
    if (const auto omega = number(r, "omega"); omega && *omega > 0)
      line += ", period " + fixed(period_s(*omega), 2) + " s";
    line += ", " + fixed(number(r, "frames").value_or(0), 0) + " frames, " +
            fixed(number(r, "frames_lost").value_or(0), 0) + " lost";
    return line;
  }
  if (cls == "EVENT") {
    std::string line = "event " + text(r, "event");
    if (const auto t = number(r, "t")) line += " at t " + fixed(*t, 2) + " s";
    return line + ": " + text(r, "message");
  }
  if (cls == "DROPPED") {
    return "(" + fixed(number(r, "records").value_or(0), 0) + " records did not reach this reader in time)";
  }
  return {};
}

}  // namespace gyrod::tools::gyroctl
