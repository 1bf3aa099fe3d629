#include "config/source_uri.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace gyrod::config {

namespace {

constexpr double kMaxFactor = 1000.0;
constexpr std::string_view kSourceForms =
    "expected \"sim\", \"v4l2:auto\" (the first camera), \"v4l2:/dev/videoN\", a device path such as "
    "\"/dev/v4l/by-id/...\", or \"replay:PATH\"";
constexpr std::string_view kPacingForms = "expected \"realtime\", \"max\" or a speed-up factor such as 10 or 2.5";

bool starts_with(std::string_view text, std::string_view prefix) {
  return text.substr(0, prefix.size()) == prefix;
}

}  // namespace

SourceConfig parse_source_uri(std::string_view text) {
  SourceConfig source;
  if (text == "sim") {
    source.kind = SourceConfig::Kind::sim;
    return source;
  }
  std::string_view path;
  if (starts_with(text, "v4l2:")) {
    source.kind = SourceConfig::Kind::v4l2;
    path = text.substr(5);
    if (!starts_with(path, "/") && path != "auto") {
      throw InputError("source '" + std::string(text) +
                       "': the V4L2 device must be an absolute path, e.g. v4l2:/dev/video0, or \"auto\" "
                       "(v4l2:auto, the first camera)");
    }
  } else if (starts_with(text, "/dev/")) {
    source.kind = SourceConfig::Kind::v4l2;
    path = text;
  } else if (starts_with(text, "replay:")) {
    source.kind = SourceConfig::Kind::replay;
    path = text.substr(7);
    if (path.empty()) {
      throw InputError(
          "source 'replay:' names no recording; expected replay:PATH (a recording, an image-sequence "
          "directory or a video file)");
    }
  } else {
    throw InputError("source '" + std::string(text) + "' is not a source; " + std::string(kSourceForms));
  }
  source.path = std::string(path);
  return source;
}

Pacing pacing_factor(double factor) {
  if (!std::isfinite(factor) || factor <= 0.0 || factor > kMaxFactor) {
    throw InputError("speed factor " + std::to_string(factor) + " is out of range; expected 0 < factor <= 1000, or " +
                     "\"realtime\" or \"max\"");
  }
  return Pacing{Pacing::Mode::factor, factor};
}

Pacing parse_pacing(std::string_view text) {
  if (text == "realtime") return Pacing{Pacing::Mode::realtime, 1.0};
  if (text == "max") return Pacing{Pacing::Mode::max, 1.0};
  std::string_view number = text;
  if (!number.empty() && (number.back() == 'x' || number.back() == 'X')) number.remove_suffix(1);
  double factor = 0.0;
  const auto* end = number.data() + number.size();
  const auto [ptr, ec] = std::from_chars(number.data(), end, factor);
  if (number.empty() || ec != std::errc() || ptr != end) {
    throw InputError("speed '" + std::string(text) + "' is not a pacing; " + std::string(kPacingForms));
  }
  return pacing_factor(factor);
}

std::string to_uri(const SourceConfig& source) {
  switch (source.kind) {
    case SourceConfig::Kind::sim:
      return "sim";
    case SourceConfig::Kind::v4l2:
      return "v4l2:" + source.path;
    case SourceConfig::Kind::replay:
      return "replay:" + source.path;
  }
  return "sim";
}

}  // namespace gyrod::config
