#pragma once
// Locks the controls that would ruin a measurement, through VIDIOC_S_EXT_CTRLS, one
// control per call so a camera that lacks or refuses one still gets the rest: auto
// exposure off (manual mode), exposure priority (dynamic frame rate) off, auto gain
// off, auto white balance off, autofocus off; then the manual values and the power-line
// frequency from [camera]. Masters are set before the controls they gate (uvcvideo
// refuses a manual value while its auto master is on). Every control is read back;
// what was found, set and read back is logged and reported.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "capture/camera_config.hpp"
#include "capture/device_io.hpp"
#include "capture/log.hpp"

namespace gyrod::capture {

struct ControlOutcome {
  std::uint32_t id = 0;
  std::string name;        ///< the driver's name if present, else the V4L2 name
  bool present = false;    ///< the camera has this control
  bool auto_mode = false;  ///< one of the automatic modes that must be off
  std::optional<std::int32_t> before;
  std::optional<std::int32_t> requested;
  std::optional<std::int32_t> after;  ///< read back after setting
  int error = 0;                      ///< errno of VIDIOC_S_EXT_CTRLS, 0 if it worked or was not tried
};

struct ControlReport {
  std::vector<ControlOutcome> controls;
  std::vector<std::string> problems;  ///< auto modes left on, values refused or changed by the driver
  [[nodiscard]] const ControlOutcome* find(std::uint32_t id) const;
};

/// Never throws for a control the camera lacks or refuses: that is reported.
ControlReport lock_controls(DeviceIo& io, int fd, const ControlSettings& settings, const LogSink& log);

}  // namespace gyrod::capture
