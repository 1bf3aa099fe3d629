#pragma once
// The controls of a fake V4L2 device with the kernel's semantics (uvcvideo flavour):
// QUERYCTRL/QUERY_EXT_CTRL (NEXT_CTRL enumeration), QUERYMENU, G/S/TRY_EXT_CTRLS and
// G/S_CTRL; integers are clamped and rounded to the step, menus and booleans
// validated, read-only controls refuse writes (EACCES), and a manual control whose
// auto master is on refuses writes (EACCES) as uvcvideo does.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <linux/videodev2.h>

namespace gyrod::capture {

struct FakeControl {
  std::uint32_t id = 0;
  std::uint32_t type = V4L2_CTRL_TYPE_INTEGER;
  std::string name;
  std::int32_t minimum = 0;
  std::int32_t maximum = 0;
  std::int32_t step = 1;
  std::int32_t default_value = 0;
  std::uint32_t flags = 0;
  std::vector<std::string> menu;   ///< menu item names by value; an empty name is a value the camera skips
  std::uint32_t master_id = 0;     ///< auto control that makes this one inactive ...
  std::int32_t master_manual = 0;  ///< ... unless it has this value
  std::int32_t value = 0;
};

/// The controls of a typical UVC webcam (a C920's set): exposure auto in aperture
/// priority, dynamic frame rate on, auto white balance and continuous autofocus on,
/// power line 60 Hz, and no auto gain.
[[nodiscard]] std::vector<FakeControl> uvc_webcam_controls();

/// The same plus a "Gain, Automatic" control (on) that is master of Gain.
[[nodiscard]] std::vector<FakeControl> uvc_webcam_controls_with_autogain();

class FakeControls {
 public:
  explicit FakeControls(std::vector<FakeControl> controls);

  /// Back to defaults (a replugged camera forgets what was set).
  void reset();

  // Each returns 0 or an errno value, like the kernel handlers.
  int query(v4l2_queryctrl& q) const;
  int query_ext(v4l2_query_ext_ctrl& q) const;
  int query_menu(v4l2_querymenu& q) const;
  int get(v4l2_control& c) const;
  int set(v4l2_control& c);
  int get_ext(v4l2_ext_controls& cs) const;
  int set_ext(v4l2_ext_controls& cs, bool try_only);

  [[nodiscard]] std::optional<std::int32_t> value(std::uint32_t id) const;

 private:
  [[nodiscard]] const FakeControl* find(std::uint32_t id) const;
  FakeControl* find(std::uint32_t id);
  [[nodiscard]] const FakeControl* find_next(std::uint32_t id) const;
  [[nodiscard]] std::uint32_t flags_of(const FakeControl& c) const;
  int validate(const FakeControl& c, std::int32_t& value) const;

  std::vector<FakeControl> controls_;  // sorted by id
};

}  // namespace gyrod::capture
