#include "tools/gyroctl/watch_view.hpp"

#include <algorithm>
#include <cmath>
#include <string>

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

std::string position_text(const json& f, bool with_px = true) {
  if (const auto p = number(f, "position")) {
    std::string s = value_sigma(*p, number(f, "position_sigma"), 4, true) + " incr";
    if (const auto px = number(f, "position_px"); px && with_px) s += "   (" + fixed(*px, 2) + " px)";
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

std::string omega_text(const json& f) {
  const auto omega = number(f, "omega");
  if (!omega || *omega <= 0) return "-";
  return value_sigma(*omega, number(f, "omega_sigma"), 7) + " rad/s";
}

std::string period_text(const json& f) {
  const auto omega = number(f, "omega");
  if (!omega || *omega <= 0) return "-";
  const double period = period_s(*omega);
  std::optional<double> period_sigma;
  if (const auto os = number(f, "omega_sigma")) period_sigma = period * *os / *omega;
  return value_sigma(period, period_sigma, 2) + " s";
}

std::string frequency_text(const json& f) {
  if (omega_text(f) == "-") return "-";
  return omega_text(f) + "   period " + period_text(f);
}

std::string time_to_target_text(const json& f) {
  const std::string state = text(f, "state");
  if (state == "converged") return "reached";
  if (const auto t = number(f, "time_to_target")) return "about " + duration_text(*t);
  if (state == "idle") return "-";
  return "not predictable yet";
}

}  // namespace

double curve_at(const json& m, double t_s) {
  const auto b = number(m, "mean");
  const auto a = number(m, "amplitude");
  const auto lam = number(m, "damping");
  const auto w = number(m, "omega");
  const auto phi = number(m, "phase");
  if (!b || !a || !lam || !w || !phi) return std::nan("");
  return *b + number(m, "drift").value_or(0.0) * t_s + *a * std::exp(*lam * t_s) * std::cos(*w * t_s + *phi);
}

void WatchModel::take(const json& record, double now_s) {
  const std::string cls = text(record, "class");
  if (cls == "HISTORY") {
    if (record.value("running", false)) {
      const json& t = record.value("t", json::array());
      const json& lo = record.value("min", json::array());
      const json& hi = record.value("max", json::array());
      if (t.is_array() && lo.is_array() && hi.is_array() && t.size() == lo.size() && t.size() == hi.size()) {
        trace.clear();
        for (std::size_t i = 0; i < t.size(); ++i) {
          if (t[i].is_number() && lo[i].is_number() && hi[i].is_number()) {
            trace.add_range(t[i].get<double>(), lo[i].get<double>(), hi[i].get<double>());
          }
        }
      }
      if (record.contains("model") && record.at("model").is_object()) curve = record.at("model");
    }
    return;
  }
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
      curve.reset();
    } else if (running && text(record, "id") == text(*running, "id")) {
      running = record;
    }
  } else if (cls == "SUMMARY") {
    summary = record;
    running.reset();
  } else if (cls == "EVENT") {
    event = record;
    curve.reset();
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
  // Why, when the state alone does not say it (a failed check, the wrong kind).
  if ((state == "suspect" || state == "acquiring") && f.contains("state_reason")) {
    add("  why: " + text(f, "state_reason"));
  }
  add("");
  // Below 60 columns (a phone held upright) the labels shrink and long values get their
  // own lines; the numbers stay the same.
  const bool narrow = style.width < 60;
  const auto label = [narrow](const char* wide, const char* small) { return std::string(narrow ? small : wide); };
  const std::string position = label("  position      ", " pos   ") + position_text(f, !narrow);
  lines.push_back(f.contains("position") ? clip(position, style.width) : painted(position, kRed, style));
  add(label("  mean          ", " mean  ") + mean_text(f));
  if (narrow) {
    add(" T     " + period_text(f));
    add(" ω     " + omega_text(f));
  } else {
    add("  frequency     " + frequency_text(f));
  }
  add(label("  time to σ     ", " to σ  ") + time_to_target_text(f));
  if (f.contains("measurement")) {
    std::string meas = label("  measurement   ", " ") + text(f, "measurement");
    if (m.running && !narrow) meas += "  " + text(*m.running, "kind");
    std::string when;
    if (const auto t = number(f, "t")) when += "t " + duration_text(*t);
    if (const auto lost = number(f, "frames_lost"))
      when += (when.empty() ? "" : "   ") + std::string("frames lost ") + fixed(*lost, 0);
    if (narrow) {
      add(meas);
      if (!when.empty()) add(" " + when);
    } else {
      add(meas + (when.empty() ? "" : "   " + when));
    }
  } else {
    add(label("  measurement   none  (gyroctl start gyro --alpha-s GON)", " no measurement (gyroctl start)"));
  }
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
  // The trace takes what is left of the screen, 3 to 8 rows (and 2 for its time axis).
  const int rows = std::min(8, style.height - static_cast<int>(lines.size()) - 5);
  if (rows >= 3 && !m.trace.empty()) {
    double window_s = 120.0;
    if (const auto omega = number(f, "omega"); omega && *omega > 0) {
      window_s = std::clamp(1.25 * period_s(*omega), 20.0, 900.0);
    }
    add("");
    const bool with_curve = m.curve.has_value() && f.contains("t");
    add(narrow ? " last " + duration_text(window_s) + " (incr)" + (with_curve ? " . fit" : "")
               : "  trace of the last " + duration_text(window_s) + " (incr; - - the mean" +
                     (with_curve ? "; . the fit" : "") + ")");
    TracePlot::Style trace_style;
    trace_style.time_axis = true;
    trace_style.relative_time = !f.contains("t");
    trace_style.from_zero = f.contains("t");
    if (with_curve) {
      const json model = *m.curve;
      const double t_now = number(f, "t").value_or(0.0);
      // The fit where the measurement has data: not before its start, not beyond now.
      trace_style.curve = [model, t_now](double t) {
        return t >= 0.0 && t <= t_now ? curve_at(model, t) : std::nan("");
      };
    }
    const std::string indent = narrow ? "" : "  ";
    for (auto& line : m.trace.render(style.width - static_cast<int>(indent.size()), rows, window_s, number(f, "mean"),
                                     trace_style)) {
      add(indent + line);
    }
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
