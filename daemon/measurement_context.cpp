#include "daemon/measurement_context.hpp"

#include "config/source_uri.hpp"

namespace gyrod::daemon {

namespace {

std::string text_at(const nlohmann::json& object, const char* key) {
  if (!object.is_object() || !object.contains(key) || !object.at(key).is_string()) return {};
  return object.at(key).get<std::string>();
}

}  // namespace

MeasurementContext measurement_context(const config::Config& config, const nlohmann::json& capture_metadata) {
  MeasurementContext c;
  c.latitude_deg = config.site.latitude_deg;
  c.reading_sigma_gon = config.site.reading_sigma_gon;
  c.scale = ScaleSettings{config.scale.zero_px, config.scale.px_per_incr, config.scale.sign,
                          config.scale.compensate_camera_shift, config.scale.mode};
  c.source = config::to_uri(config.source);
  if (config.source.kind == config::SourceConfig::Kind::v4l2 && capture_metadata.is_object() &&
      capture_metadata.contains("camera")) {
    // The camera's identity beside the device path, which a replug may give another camera.
    const nlohmann::json& camera = capture_metadata.at("camera");
    const std::string card = text_at(camera, "card");
    const std::string bus = text_at(camera, "bus_info");
    c.camera = card + (bus.empty() ? "" : " (" + bus + ")");
  } else if (config.source.kind == config::SourceConfig::Kind::sim) {
    c.camera = "simulated display: preset " + config.sim.preset + ", scene " + config.sim.scene + ", seed " +
               std::to_string(config.sim.seed);
  }
  return c;
}

}  // namespace gyrod::daemon
