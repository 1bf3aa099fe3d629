#include "capture/fault_plan.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <utility>

#include "core/error.hpp"

namespace gyrod::capture {

namespace {

constexpr std::array<std::pair<std::string_view, FaultKind>, 10> kNames{{
    {"unplug", FaultKind::unplug},
    {"eio", FaultKind::io_error},
    {"stall", FaultKind::stall},
    {"gap", FaultKind::sequence_gap},
    {"error", FaultKind::error_flag},
    {"corrupt", FaultKind::corrupt_mjpeg},
    {"truncated", FaultKind::truncated_mjpeg},
    {"tiny", FaultKind::tiny_buffer},
    {"empty", FaultKind::empty_buffer},
    {"stray", FaultKind::stray_index},
}};

[[noreturn]] void bad(std::string_view item, const char* why) {
  throw InputError("fault '" + std::string(item) + "': " + why +
                   " (expected kind@frame[:value] with kind one of unplug, eio, stall, gap, error, corrupt, "
                   "truncated, tiny, empty, stray)");
}

Fault parse_one(std::string_view item) {
  const auto at = item.find('@');
  if (at == std::string_view::npos) bad(item, "no '@frame'");
  Fault fault;
  const auto name = item.substr(0, at);
  bool known = false;
  for (const auto& [n, kind] : kNames) {
    if (n == name) {
      fault.kind = kind;
      known = true;
    }
  }
  if (!known) bad(item, "unknown kind");
  auto rest = item.substr(at + 1);
  const auto colon = rest.find(':');
  const auto frame_text = rest.substr(0, colon);
  const auto [p, ec] = std::from_chars(frame_text.data(), frame_text.data() + frame_text.size(), fault.frame);
  if (ec != std::errc() || p != frame_text.data() + frame_text.size() || fault.frame < 0) {
    bad(item, "frame must be a non-negative integer");
  }
  if (colon != std::string_view::npos) {
    const auto value = rest.substr(colon + 1);
    double v = 0.0;
    const auto [q, ec2] = std::from_chars(value.data(), value.data() + value.size(), v);
    if (ec2 != std::errc() || q != value.data() + value.size() || !std::isfinite(v) || v < 0.0) {
      bad(item, "value must be a non-negative number");
    }
    if (fault.kind == FaultKind::sequence_gap) {
      if (v < 1.0 || v != std::floor(v)) bad(item, "a gap counts whole frames (>= 1)");
      fault.count = static_cast<std::int64_t>(v);
    } else {
      fault.seconds = v;
    }
  }
  return fault;
}

}  // namespace

FaultPlan parse_fault_plan(std::string_view text) {
  FaultPlan plan;
  while (!text.empty()) {
    const auto comma = text.find(',');
    const auto item = text.substr(0, comma);
    if (!item.empty()) plan.push_back(parse_one(item));
    if (comma == std::string_view::npos) break;
    text.remove_prefix(comma + 1);
  }
  return plan;
}

std::string_view to_string(FaultKind kind) {
  for (const auto& [name, k] : kNames) {
    if (k == kind) return name;
  }
  return "?";
}

}  // namespace gyrod::capture
