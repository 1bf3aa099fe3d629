#include "daemon/recording_metadata.hpp"

#include "config/source_uri.hpp"

namespace gyrod::daemon {

nlohmann::json recording_metadata(const config::Config& config, nlohmann::json capture) {
  nlohmann::json m = capture.is_object() ? std::move(capture) : nlohmann::json::object();
  m["recorded_by"] = "gyrod RECORD";
  m["config"] = {
      {"source", config::to_uri(config.source)},
      {"scale",
       {{"zero_px", config.scale.zero_px}, {"px_per_incr", config.scale.px_per_incr}, {"sign", config.scale.sign}}},
      {"pointer",
       {{"rows", {config.pointer.rows[0], config.pointer.rows[1]}},
        {"polarity", core::readout::name(config.pointer.polarity)}}},
  };
  return m;
}

}  // namespace gyrod::daemon
