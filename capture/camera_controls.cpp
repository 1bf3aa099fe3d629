#include "capture/camera_controls.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>

namespace gyrod::capture {

namespace {

struct Step {
  std::uint32_t id;
  const char* name;
  bool auto_mode;
  std::optional<std::int32_t> value;
};

std::optional<std::int32_t> get_value(DeviceIo& io, int fd, std::uint32_t id) {
  v4l2_ext_control c{};
  c.id = id;
  v4l2_ext_controls cs{};
  cs.which = V4L2_CTRL_WHICH_CUR_VAL;
  cs.count = 1;
  cs.controls = &c;
  if (xioctl(io, fd, VIDIOC_G_EXT_CTRLS, &cs) != 0) return std::nullopt;
  return std::int32_t{c.value};
}

int set_value(DeviceIo& io, int fd, std::uint32_t id, std::int32_t value) {
  v4l2_ext_control c{};
  c.id = id;
  c.value = value;
  v4l2_ext_controls cs{};
  cs.which = V4L2_CTRL_WHICH_CUR_VAL;
  cs.count = 1;
  cs.controls = &c;
  return xioctl(io, fd, VIDIOC_S_EXT_CTRLS, &cs) == 0 ? 0 : errno;
}

bool menu_has(DeviceIo& io, int fd, std::uint32_t id, std::int32_t value) {
  v4l2_querymenu m{};
  m.id = id;
  m.index = static_cast<std::uint32_t>(value);
  return xioctl(io, fd, VIDIOC_QUERYMENU, &m) == 0;
}

std::string text(const std::optional<std::int32_t>& v) {
  return v ? std::to_string(*v) : std::string("?");
}

}  // namespace

const ControlOutcome* ControlReport::find(std::uint32_t id) const {
  for (const auto& c : controls) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

ControlReport lock_controls(DeviceIo& io, int fd, const ControlSettings& s, const LogSink& log) {
  std::optional<std::int32_t> exposure;
  if (s.exposure_s) exposure = static_cast<std::int32_t>(std::lround(*s.exposure_s * 1e4));  // 100 us units
  std::optional<std::int32_t> power_line;
  if (s.power_line_hz) {
    power_line = *s.power_line_hz == 50   ? V4L2_CID_POWER_LINE_FREQUENCY_50HZ
                 : *s.power_line_hz == 60 ? V4L2_CID_POWER_LINE_FREQUENCY_60HZ
                                          : V4L2_CID_POWER_LINE_FREQUENCY_DISABLED;
  }
  // Masters first: each auto mode goes off before the manual value it gates is written.
  const Step steps[] = {
      {V4L2_CID_EXPOSURE_AUTO, "auto exposure", true, V4L2_EXPOSURE_MANUAL},
      {V4L2_CID_EXPOSURE_AUTO_PRIORITY, "exposure priority (dynamic frame rate)", true, 0},
      {V4L2_CID_EXPOSURE_ABSOLUTE, "exposure (100 us)", false, exposure},
      {V4L2_CID_AUTOGAIN, "auto gain", true, 0},
      {V4L2_CID_GAIN, "gain", false, s.gain},
      {V4L2_CID_AUTO_WHITE_BALANCE, "auto white balance", true, 0},
      {V4L2_CID_AUTO_N_PRESET_WHITE_BALANCE, "white balance preset", true, V4L2_WHITE_BALANCE_MANUAL},
      {V4L2_CID_WHITE_BALANCE_TEMPERATURE, "white balance temperature (K)", false, s.white_balance_k},
      {V4L2_CID_FOCUS_AUTO, "autofocus", true, 0},
      {V4L2_CID_FOCUS_ABSOLUTE, "focus", false, s.focus},
      {V4L2_CID_POWER_LINE_FREQUENCY, "power line frequency", false, power_line},
  };

  // What the camera has, for the log.
  v4l2_query_ext_ctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  int listed = 0;
  while (xioctl(io, fd, VIDIOC_QUERY_EXT_CTRL, &q) == 0 && listed < 256) {
    if ((q.flags & V4L2_CTRL_FLAG_DISABLED) == 0 && q.type != V4L2_CTRL_TYPE_CTRL_CLASS) {
      logf(log, LogLevel::debug, "camera control 0x%08x '%s': range %lld..%lld, default %lld, value %s%s", q.id, q.name,
           static_cast<long long>(q.minimum), static_cast<long long>(q.maximum),
           static_cast<long long>(q.default_value), text(get_value(io, fd, q.id)).c_str(),
           (q.flags & V4L2_CTRL_FLAG_INACTIVE) != 0 ? " (inactive)" : "");
    }
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
    ++listed;
  }

  ControlReport report;
  for (const Step& step : steps) {
    ControlOutcome out;
    out.id = step.id;
    out.name = step.name;
    out.auto_mode = step.auto_mode;
    v4l2_query_ext_ctrl query{};
    query.id = step.id;
    out.present = xioctl(io, fd, VIDIOC_QUERY_EXT_CTRL, &query) == 0 && (query.flags & V4L2_CTRL_FLAG_DISABLED) == 0;
    if (!out.present) {
      if (!step.auto_mode && step.value) {
        report.problems.push_back(std::string("the camera has no ") + step.name + " control: the configured value " +
                                  std::to_string(*step.value) + " is not applied");
        logf(log, LogLevel::warning, "camera control %s: not present; configured %d ignored", step.name, *step.value);
      } else {
        logf(log, LogLevel::info, "camera control %s: not present", step.name);
      }
      report.controls.push_back(out);
      continue;
    }
    out.name = query.name;
    out.before = get_value(io, fd, step.id);
    out.requested = step.value;
    if (step.value) {
      if (query.type == V4L2_CTRL_TYPE_MENU && !menu_has(io, fd, step.id, *step.value)) {
        out.error = EINVAL;
      } else {
        out.error = set_value(io, fd, step.id, *step.value);
      }
    }
    out.after = get_value(io, fd, step.id);
    if (step.value) {
      if (out.error != 0) {
        report.problems.push_back(std::string(step.name) + " could not be set to " + std::to_string(*step.value) +
                                  ": " + std::strerror(out.error));
        logf(log, LogLevel::warning, "camera control %s ('%s'): was %s, setting %d failed (%s), reads %s", step.name,
             query.name, text(out.before).c_str(), *step.value, std::strerror(out.error), text(out.after).c_str());
      } else if (out.after != step.value) {
        report.problems.push_back(std::string(step.name) + ": requested " + std::to_string(*step.value) +
                                  ", the camera reads back " + text(out.after));
        logf(log, LogLevel::warning, "camera control %s ('%s'): was %s, set %d, reads back %s", step.name, query.name,
             text(out.before).c_str(), *step.value, text(out.after).c_str());
      } else {
        logf(log, LogLevel::info, "camera control %s ('%s'): was %s, set %d, reads back %s", step.name, query.name,
             text(out.before).c_str(), *step.value, text(out.after).c_str());
      }
    } else {
      logf(log, LogLevel::info, "camera control %s ('%s'): %s (left as is)", step.name, query.name,
           text(out.after).c_str());
    }
    report.controls.push_back(out);
  }
  return report;
}

}  // namespace gyrod::capture
