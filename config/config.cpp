#include "config/config.hpp"

#include <cstdio>

namespace gyrod::config {

const FitKindConfig& FitConfig::of(MeasurementKind kind) const {
  switch (kind) {
    case MeasurementKind::tape_zero:
      return tape_zero;
    case MeasurementKind::tracking:
      return tracking;
    case MeasurementKind::gyro:
      break;
  }
  return gyro;
}

bool MeasurementConfig::autostart_for(SourceConfig::Kind source) const {
  if (autostart) return *autostart;
  return source != SourceConfig::Kind::v4l2;
}

std::optional<MeasurementKind> measurement_kind_from(std::string_view name) {
  for (const auto kind : {MeasurementKind::gyro, MeasurementKind::tape_zero, MeasurementKind::tracking}) {
    if (name == core::fit::to_string(kind)) return kind;
  }
  return std::nullopt;
}

const char* to_string(SourceConfig::Kind kind) {
  switch (kind) {
    case SourceConfig::Kind::v4l2:
      return "v4l2";
    case SourceConfig::Kind::replay:
      return "replay";
    case SourceConfig::Kind::sim:
      break;
  }
  return "sim";
}

std::string to_string(const Pacing& pacing) {
  switch (pacing.mode) {
    case Pacing::Mode::realtime:
      return "realtime";
    case Pacing::Mode::max:
      return "max";
    case Pacing::Mode::factor:
      break;
  }
  char text[32];
  std::snprintf(text, sizeof text, "%gx", pacing.factor);
  return text;
}

}  // namespace gyrod::config
