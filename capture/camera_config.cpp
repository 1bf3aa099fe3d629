#include "capture/camera_config.hpp"

#include <string>

#include "core/error.hpp"

namespace gyrod::capture {

void validate(const CameraConfig& config) {
  if ((config.width_px == 0) != (config.height_px == 0)) {
    throw InputError("[camera] width and height: give both (e.g. 640 and 480) or neither");
  }
  if (config.width_px > 16384 || config.height_px > 16384) {
    throw InputError("[camera] width/height must be at most 16384 px");
  }
  if (!(config.fps >= 0.0 && config.fps <= 1000.0)) {
    throw InputError("[camera] fps must be in [0, 1000] (0 keeps the driver's rate)");
  }
  if (config.buffer_count < 3 || config.buffer_count > 32) {
    throw InputError("[camera] buffers must be 3..32 (6 is a good default), not " +
                     std::to_string(config.buffer_count));
  }
  const auto& c = config.controls;
  if (c.exposure_s && !(*c.exposure_s > 0.0 && *c.exposure_s <= 1.0)) {
    throw InputError("[camera] exposure_s must be in (0, 1] s, e.g. 0.01");
  }
  if (c.power_line_hz && *c.power_line_hz != 0 && *c.power_line_hz != 50 && *c.power_line_hz != 60) {
    throw InputError("[camera] power_line_hz must be 0 (off), 50 or 60, not " + std::to_string(*c.power_line_hz));
  }
}

}  // namespace gyrod::capture
