#include "tools/gyroctl/status_view.hpp"

#include <optional>
#include <sstream>

#include "tools/gyroctl/record_fields.hpp"
#include "tools/gyroctl/text_format.hpp"

namespace gyrod::tools::gyroctl {

namespace {

using nlohmann::json;

std::string count(const json& j, const char* key) {
  return fixed(number(j, key).value_or(0), 0);
}

std::string source_state_words(const std::string& state) {
  if (state == "streaming") return "streaming";
  if (state == "starting") return "starting (opening the camera)";
  if (state == "waiting") return "WAITING: the camera is gone or stalled; gyrod reopens it (check the cable)";
  if (state == "ended") return "ended (the replay or simulation is over)";
  if (state == "failed") return "FAILED (journalctl -u gyrod says why)";
  return state;
}

}  // namespace

std::string status_text(const json& s, const std::string& socket) {
  std::ostringstream o;
  const auto row = [&o](const std::string& label, const std::string& value) {
    // Pad by characters, not bytes: labels may hold a σ (two bytes in UTF-8).
    std::size_t width = 0;
    for (const char c : label) width += (static_cast<unsigned char>(c) & 0xC0) != 0x80 ? 1 : 0;
    o << "  " << label << std::string(width < 13 ? 13 - width : 1, ' ') << value << '\n';
  };
  o << "gyrod " << text(s, "release") << " on " << socket << ", up " << duration_text(number(s, "uptime").value_or(0))
    << ", " << count(s, "clients") << " client(s)\n";
  row("source", short_source(text(s, "source")));
  row("state", source_state_words(text(s, "source_state")) + ", " + fixed(number(s, "fps").value_or(0), 1) + " fps");
  std::string frames = count(s, "frames") + " processed, " + count(s, "frames_lost") + " lost by the source";
  if (number(s, "dropped").value_or(0) > 0) frames += ", " + count(s, "dropped") + " NOT PUBLISHED (gyrod fell behind)";
  row("frames", frames);
  const std::string journal = text(s, "journal");
  row("journal", (journal == "ok" ? std::string("ok")
                                  : "FAILING: measurements are not crash-safe (disk full? journalctl -u gyrod)") +
                     (number(s, "recovered").value_or(0) > 0
                          ? ", " + count(s, "recovered") + " measurement(s) recovered after a crash (gyroctl results)"
                          : ""));
  if (s.contains("total_station")) {
    const std::string tps = text(s, "total_station");
    if (tps == "connected") {
      row("total station", "connected: " + text(s, "total_station_instrument") + ", reading sigma " +
                               fixed(number(s, "total_station_sigma").value_or(0) * 1000.0, 2) + " mgon");
    } else if (tps == "disconnected") {
      row("total station", "DISCONNECTED: " + text(s, "total_station_reason"));
    } else {
      row("total station", tps + " (type alpha_s and z; [total_station] in gyrod's config)");
    }
  }
  o << '\n';
  if (s.contains("measurement")) {
    std::string m = text(s, "measurement") + " (" + text(s, "kind") + "), started " + text(s, "started");
    if (const auto t = number(s, "t")) m += ", running " + duration_text(*t);
    row("measurement", m);
  } else {
    row("measurement", "none (start one: gyroctl start gyro --alpha-s GON)");
  }
  row("fit", state_words(text(s, "state")));
  if (const auto p = number(s, "position")) {
    std::string pos = value_sigma(*p, number(s, "position_sigma"), 4, true) + " incr";
    if (const auto px = number(s, "position_px")) pos += " (" + fixed(*px, 2) + " px)";
    row("position", pos);
  } else if (s.contains("seq")) {
    row("position", "no reading: " + (text(s, "reason").empty() ? std::string("no pointer") : text(s, "reason")));
  }
  if (const auto mean = number(s, "mean")) {
    row("mean", value_sigma(*mean, number(s, "mean_sigma"), 5, true) + " incr");
  }
  if (const auto omega = number(s, "omega"); omega && *omega > 0) {
    std::string f =
        value_sigma(*omega, number(s, "omega_sigma"), 7) + " rad/s, period " + fixed(period_s(*omega), 2) + " s";
    row("frequency", f);
  }
  if (const auto a = number(s, "amplitude")) {
    std::string amp = value_sigma(*a, number(s, "amplitude_sigma"), 4) + " incr";
    if (const auto d = number(s, "damping"))
      amp += ", damping " + value_sigma(*d, number(s, "damping_sigma"), 7) + " 1/s";
    row("amplitude", amp);
  }
  if (text(s, "state") == "converged") {
    row("to target σ", "reached");
  } else if (const auto t = number(s, "time_to_target")) {
    row("to target σ", "about " + duration_text(*t));
  }
  return o.str();
}

}  // namespace gyrod::tools::gyroctl
