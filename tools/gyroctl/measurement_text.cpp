#include "tools/gyroctl/measurement_text.hpp"

#include <optional>

#include "tools/gyroctl/record_fields.hpp"
#include "tools/gyroctl/text_format.hpp"

namespace gyrod::tools::gyroctl {

namespace {

using nlohmann::json;

}  // namespace

std::string metadata_text(const json& r) {
  std::string out;
  const auto add = [&out](const std::string& piece) { out += (out.empty() ? "" : ", ") + piece; };
  const auto reading = [&](const char* name, const char* sigma, const char* unit, int decimals) {
    if (const auto v = number(r, name)) {
      add(std::string(name) + " " + value_sigma(*v, number(r, sigma), decimals) + " " + unit);
    }
  };
  reading("alpha_s", "alpha_s_sigma", "gon", 5);
  reading("z", "z_sigma", "gon", 5);
  if (text(r, "w1k_source") != "readings") reading("w1k", "w1k_sigma", "rad/s", 9);
  if (r.contains("note")) add("note \"" + text(r, "note") + "\"");
  return out;
}

std::string readings_text(const json& r) {
  const auto count = number(r, "readings");
  if (!count) return "no circle readings";
  std::string out = fixed(*count, 0) + " circle readings";
  if (const auto rejected = number(r, "readings_rejected"); rejected && *rejected > 0) {
    out += " (" + fixed(*rejected, 0) + " left out as blunders)";
  }
  const auto w1k = number(r, "w1k");
  const auto mean = number(r, "readings_mean");
  if (w1k && mean && text(r, "w1k_source") == "readings") {
    out += ": w1k " + value_sigma(*w1k, number(r, "w1k_sigma"), 8) + " rad/s (period " + fixed(period_s(*w1k), 1) +
           " s), tracking mean " + value_sigma(*mean, number(r, "readings_mean_sigma"), 4) + " gon";
  } else if (mean) {
    out += ": tracking mean " + value_sigma(*mean, number(r, "readings_mean_sigma"), 4) +
           " gon (w1k as entered: " + fixed(w1k.value_or(0.0), 9) + " rad/s)";
  } else {
    out += ": w1k not yet: " + text(r, "readings_reason");
  }
  return out;
}

std::string started_text(const json& m) {
  std::string out = "started " + text(m, "id") + " (" + text(m, "kind") + ") at " + text(m, "started");
  const std::string meta = metadata_text(m);
  if (!meta.empty()) out += "; " + meta;
  return out + "\n";
}

std::string summary_text(const json& s) {
  std::string out = text(s, "id") + " (" + text(s, "kind") + ") ended: " + text(s, "end");
  if (const auto t = number(s, "t")) out += " after " + duration_text(*t);
  out += ", " + fixed(number(s, "frames").value_or(0), 0) + " frames, " +
         fixed(number(s, "frames_lost").value_or(0), 0) + " lost\n";
  if (const auto mean = number(s, "mean")) {
    out += "  mean       " + value_sigma(*mean, number(s, "mean_sigma"), 5, true) + " incr\n";
  } else {
    out += "  mean       not determined (too short: a mean needs a good part of a swing)\n";
  }
  if (const auto omega = number(s, "omega"); omega && *omega > 0) {
    out += "  frequency  " + value_sigma(*omega, number(s, "omega_sigma"), 7) + " rad/s, period " +
           fixed(period_s(*omega), 2) + " s\n";
  }
  if (const auto omega2 = number(s, "omega2")) {
    out += "  overtone   " + value_sigma(*omega2, number(s, "omega2_sigma"), 6) + " rad/s\n";
  }
  out += "  fit        " + state_words(text(s, "state")) + "\n";
  const std::string meta = metadata_text(s);
  if (!meta.empty()) out += "  metadata   " + meta + "\n";
  if (s.contains("readings")) out += "  readings   " + readings_text(s) + "\n";
  return out;
}

}  // namespace gyrod::tools::gyroctl
