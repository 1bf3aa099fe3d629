#include "link/station_faults.hpp"

#include <charconv>
#include <cstdio>

#include "core/error.hpp"

namespace gyrod::link {

namespace {

constexpr const char* kGrammar =
    "expected comma-separated items such as timeout=0.02, garbage=0.02, busy=0.02, error=0.01, late=0.01, "
    "warning=0.01 (probabilities per request) or unplug@N:S (after N requests, S seconds away)";

double number(std::string_view text, std::string_view item) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || !(value >= 0.0)) {
    throw InputError("station faults: bad number in \"" + std::string(item) + "\"; " + kGrammar);
  }
  return value;
}

}  // namespace

StationFaults parse_station_faults(std::string_view text) {
  StationFaults f;
  while (!text.empty()) {
    const std::size_t comma = text.find(',');
    const std::string_view item = text.substr(0, comma);
    text = comma == std::string_view::npos ? std::string_view{} : text.substr(comma + 1);
    if (item.empty()) continue;
    if (item.substr(0, 7) == "unplug@") {
      const std::string_view spec = item.substr(7);
      const std::size_t colon = spec.find(':');
      if (colon == std::string_view::npos)
        throw InputError("station faults: \"" + std::string(item) + "\"; " + kGrammar);
      UnplugFault u;
      u.after_requests = static_cast<std::uint64_t>(number(spec.substr(0, colon), item));
      u.seconds = number(spec.substr(colon + 1), item);
      f.unplugs.push_back(u);
      continue;
    }
    const std::size_t equals = item.find('=');
    if (equals == std::string_view::npos)
      throw InputError("station faults: \"" + std::string(item) + "\"; " + kGrammar);
    const std::string_view key = item.substr(0, equals);
    const double p = number(item.substr(equals + 1), item);
    if (p > 1.0) throw InputError("station faults: \"" + std::string(item) + "\" is not a probability in [0, 1]");
    if (key == "timeout") {
      f.timeout = p;
    } else if (key == "garbage") {
      f.garbage = p;
    } else if (key == "busy") {
      f.busy = p;
    } else if (key == "error") {
      f.error = p;
    } else if (key == "late") {
      f.late = p;
    } else if (key == "warning") {
      f.warning = p;
    } else {
      throw InputError("station faults: unknown fault \"" + std::string(key) + "\"; " + kGrammar);
    }
  }
  if (f.timeout + f.garbage + f.busy + f.error + f.late + f.warning > 1.0) {
    throw InputError("station faults: the probabilities add up to more than 1");
  }
  return f;
}

std::string to_string(const StationFaults& f) {
  std::string out;
  const auto add = [&out](const char* name, double p) {
    if (p <= 0.0) return;
    char text[64];
    std::snprintf(text, sizeof text, "%s%s=%g", out.empty() ? "" : ",", name, p);
    out += text;
  };
  add("timeout", f.timeout);
  add("garbage", f.garbage);
  add("busy", f.busy);
  add("error", f.error);
  add("late", f.late);
  add("warning", f.warning);
  for (const auto& u : f.unplugs) {
    char text[64];
    std::snprintf(text, sizeof text, "%sunplug@%llu:%g", out.empty() ? "" : ",",
                  static_cast<unsigned long long>(u.after_requests), u.seconds);
    out += text;
  }
  return out;
}

}  // namespace gyrod::link
