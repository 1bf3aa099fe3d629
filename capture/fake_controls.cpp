#include "capture/fake_controls.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "capture/fixed_string.hpp"

namespace gyrod::capture {

namespace {

FakeControl integer(std::uint32_t id, const char* name, std::int32_t min, std::int32_t max, std::int32_t step,
                    std::int32_t def) {
  FakeControl c;
  c.id = id;
  c.name = name;
  c.minimum = min;
  c.maximum = max;
  c.step = step;
  c.default_value = def;
  return c;
}

FakeControl boolean(std::uint32_t id, const char* name, std::int32_t def) {
  FakeControl c = integer(id, name, 0, 1, 1, def);
  c.type = V4L2_CTRL_TYPE_BOOLEAN;
  return c;
}

FakeControl menu(std::uint32_t id, const char* name, std::vector<std::string> items, std::int32_t def) {
  FakeControl c = integer(id, name, 0, static_cast<std::int32_t>(items.size()) - 1, 1, def);
  c.type = V4L2_CTRL_TYPE_MENU;
  c.menu = std::move(items);
  while (!c.menu.empty() && c.menu[static_cast<std::size_t>(c.minimum)].empty()) ++c.minimum;
  return c;
}

FakeControl slave(FakeControl c, std::uint32_t master, std::int32_t manual) {
  c.master_id = master;
  c.master_manual = manual;
  return c;
}

}  // namespace

std::vector<FakeControl> uvc_webcam_controls() {
  std::vector<FakeControl> c;
  c.push_back(integer(V4L2_CID_BRIGHTNESS, "Brightness", 0, 255, 1, 128));
  c.push_back(integer(V4L2_CID_CONTRAST, "Contrast", 0, 255, 1, 128));
  c.push_back(integer(V4L2_CID_GAIN, "Gain", 0, 255, 1, 0));
  c.push_back(menu(V4L2_CID_POWER_LINE_FREQUENCY, "Power Line Frequency", {"Disabled", "50 Hz", "60 Hz"}, 2));
  c.push_back(boolean(V4L2_CID_AUTO_WHITE_BALANCE, "White Balance, Automatic", 1));
  c.push_back(slave(integer(V4L2_CID_WHITE_BALANCE_TEMPERATURE, "White Balance Temperature", 2000, 6500, 1, 4000),
                    V4L2_CID_AUTO_WHITE_BALANCE, 0));
  c.push_back(integer(V4L2_CID_SHARPNESS, "Sharpness", 0, 255, 1, 128));
  c.push_back(menu(V4L2_CID_EXPOSURE_AUTO, "Auto Exposure", {"", "Manual Mode", "", "Aperture Priority Mode"}, 3));
  c.push_back(slave(integer(V4L2_CID_EXPOSURE_ABSOLUTE, "Exposure Time, Absolute", 3, 2047, 1, 250),
                    V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_MANUAL));
  c.push_back(boolean(V4L2_CID_EXPOSURE_AUTO_PRIORITY, "Exposure, Dynamic Framerate", 1));
  c.push_back(slave(integer(V4L2_CID_FOCUS_ABSOLUTE, "Focus, Absolute", 0, 250, 5, 0), V4L2_CID_FOCUS_AUTO, 0));
  c.push_back(boolean(V4L2_CID_FOCUS_AUTO, "Focus, Automatic Continuous", 1));
  for (auto& x : c) x.value = x.default_value;
  return c;
}

std::vector<FakeControl> uvc_webcam_controls_with_autogain() {
  auto c = uvc_webcam_controls();
  for (auto& x : c) {
    if (x.id == V4L2_CID_GAIN) x = slave(x, V4L2_CID_AUTOGAIN, 0);
  }
  auto autogain = boolean(V4L2_CID_AUTOGAIN, "Gain, Automatic", 1);
  autogain.value = 1;
  c.push_back(autogain);
  return c;
}

FakeControls::FakeControls(std::vector<FakeControl> controls) : controls_(std::move(controls)) {
  std::sort(controls_.begin(), controls_.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  reset();
}

void FakeControls::reset() {
  for (auto& c : controls_) c.value = c.default_value;
}

const FakeControl* FakeControls::find(std::uint32_t id) const {
  const auto it = std::lower_bound(controls_.begin(), controls_.end(), id,
                                   [](const FakeControl& c, std::uint32_t v) { return c.id < v; });
  return it != controls_.end() && it->id == id ? &*it : nullptr;
}

FakeControl* FakeControls::find(std::uint32_t id) {
  return const_cast<FakeControl*>(static_cast<const FakeControls*>(this)->find(id));
}

const FakeControl* FakeControls::find_next(std::uint32_t id) const {
  const auto it = std::upper_bound(controls_.begin(), controls_.end(), id,
                                   [](std::uint32_t v, const FakeControl& c) { return v < c.id; });
  return it != controls_.end() ? &*it : nullptr;
}

std::uint32_t FakeControls::flags_of(const FakeControl& c) const {
  std::uint32_t flags = c.flags;
  if (c.master_id != 0) {
    const FakeControl* master = find(c.master_id);
    if (master != nullptr && master->value != c.master_manual) flags |= V4L2_CTRL_FLAG_INACTIVE;
  }
  return flags;
}

std::optional<std::int32_t> FakeControls::value(std::uint32_t id) const {
  const FakeControl* c = find(id);
  return c != nullptr ? std::optional<std::int32_t>(c->value) : std::nullopt;
}

int FakeControls::query_ext(v4l2_query_ext_ctrl& q) const {
  const std::uint32_t next = q.id & (V4L2_CTRL_FLAG_NEXT_CTRL | V4L2_CTRL_FLAG_NEXT_COMPOUND);
  const std::uint32_t id = q.id & ~(V4L2_CTRL_FLAG_NEXT_CTRL | V4L2_CTRL_FLAG_NEXT_COMPOUND);
  const FakeControl* c = next != 0 ? find_next(id) : find(id);
  if (c == nullptr) return EINVAL;
  std::memset(&q, 0, sizeof q);
  q.id = c->id;
  q.type = c->type;
  copy_fixed_string(q.name, c->name);
  q.minimum = c->minimum;
  q.maximum = c->maximum;
  q.step = static_cast<std::uint64_t>(c->step);
  q.default_value = c->default_value;
  q.flags = flags_of(*c);
  q.elem_size = sizeof(std::int32_t);
  q.elems = 1;
  q.nr_of_dims = 0;
  return 0;
}

int FakeControls::query(v4l2_queryctrl& q) const {
  v4l2_query_ext_ctrl e{};
  e.id = q.id;
  if (const int r = query_ext(e); r != 0) return r;
  std::memset(&q, 0, sizeof q);
  q.id = e.id;
  q.type = e.type;
  std::memcpy(q.name, e.name, sizeof q.name - 1);
  q.minimum = static_cast<std::int32_t>(e.minimum);
  q.maximum = static_cast<std::int32_t>(e.maximum);
  q.step = static_cast<std::int32_t>(e.step);
  q.default_value = static_cast<std::int32_t>(e.default_value);
  q.flags = e.flags;
  return 0;
}

int FakeControls::query_menu(v4l2_querymenu& q) const {
  const FakeControl* c = find(q.id);
  if (c == nullptr || c->type != V4L2_CTRL_TYPE_MENU) return EINVAL;
  const auto index = static_cast<std::int64_t>(q.index);
  if (index < c->minimum || index > c->maximum || c->menu[q.index].empty()) return EINVAL;
  // v4l2_querymenu is packed: copy through a plain array.
  char name[sizeof q.name];
  copy_fixed_string(name, c->menu[q.index]);
  std::memcpy(&q.name, name, sizeof name);
  return 0;
}

int FakeControls::validate(const FakeControl& c, std::int32_t& value) const {
  switch (c.type) {
    case V4L2_CTRL_TYPE_BOOLEAN:
      value = value != 0 ? 1 : 0;
      return 0;
    case V4L2_CTRL_TYPE_MENU:
      if (value < c.minimum || value > c.maximum || c.menu[static_cast<std::size_t>(value)].empty()) return EINVAL;
      return 0;
    default: {
      // The kernel clamps integers into range and rounds them to the step.
      std::int64_t v = std::clamp<std::int64_t>(value, c.minimum, c.maximum);
      if (c.step > 1) {
        const std::int64_t offset = v - c.minimum;
        v = c.minimum + (offset + c.step / 2) / c.step * c.step;
        if (v > c.maximum) v -= c.step;
      }
      value = static_cast<std::int32_t>(v);
      return 0;
    }
  }
}

int FakeControls::get(v4l2_control& ctl) const {
  const FakeControl* c = find(ctl.id);
  if (c == nullptr) return EINVAL;
  if ((c->flags & V4L2_CTRL_FLAG_WRITE_ONLY) != 0) return EACCES;
  ctl.value = c->value;
  return 0;
}

int FakeControls::set(v4l2_control& ctl) {
  v4l2_ext_control one{};
  one.id = ctl.id;
  one.value = ctl.value;
  v4l2_ext_controls cs{};
  cs.which = V4L2_CTRL_WHICH_CUR_VAL;
  cs.count = 1;
  cs.controls = &one;
  const int r = set_ext(cs, false);
  if (r == 0) ctl.value = one.value;
  return r;
}

int FakeControls::get_ext(v4l2_ext_controls& cs) const {
  if (cs.which != V4L2_CTRL_WHICH_CUR_VAL && cs.which != V4L2_CTRL_WHICH_DEF_VAL && cs.which != V4L2_CTRL_CLASS_USER &&
      cs.which != V4L2_CTRL_CLASS_CAMERA) {
    return EINVAL;
  }
  for (std::uint32_t i = 0; i < cs.count; ++i) {
    const FakeControl* c = find(cs.controls[i].id);
    if (c == nullptr) {
      cs.error_idx = i;
      return EINVAL;
    }
    cs.controls[i].value = cs.which == V4L2_CTRL_WHICH_DEF_VAL ? c->default_value : c->value;
  }
  return 0;
}

int FakeControls::set_ext(v4l2_ext_controls& cs, bool try_only) {
  if (cs.which != V4L2_CTRL_WHICH_CUR_VAL && cs.which != V4L2_CTRL_CLASS_USER && cs.which != V4L2_CTRL_CLASS_CAMERA) {
    return EINVAL;
  }
  if (cs.count > 0 && cs.controls == nullptr) return EFAULT;
  // Validation first: nothing is changed unless every control is acceptable
  // (error_idx == count then says "no control was changed").
  for (std::uint32_t i = 0; i < cs.count; ++i) {
    auto& x = cs.controls[i];
    const FakeControl* c = find(x.id);
    if (c == nullptr) {
      cs.error_idx = try_only ? i : cs.count;
      return EINVAL;
    }
    if ((c->flags & V4L2_CTRL_FLAG_READ_ONLY) != 0) {
      cs.error_idx = try_only ? i : cs.count;
      return EACCES;
    }
    std::int32_t v = x.value;  // v4l2_ext_control is packed: no references into it
    if (const int r = validate(*c, v); r != 0) {
      cs.error_idx = try_only ? i : cs.count;
      return r;
    }
    x.value = v;
    if (c->master_id != 0) {
      // uvcvideo: a manual control is writable only while its master is manual, taking
      // a master set earlier in the same call into account.
      std::optional<std::int32_t> master_value;
      for (std::uint32_t j = 0; j < i; ++j) {
        if (cs.controls[j].id == c->master_id) master_value = std::int32_t{cs.controls[j].value};
      }
      if (!master_value) master_value = value(c->master_id);
      if (master_value && *master_value != c->master_manual) {
        cs.error_idx = try_only ? i : cs.count;
        return EACCES;
      }
    }
  }
  if (try_only) return 0;
  for (std::uint32_t i = 0; i < cs.count; ++i) {
    if (FakeControl* c = find(cs.controls[i].id); c != nullptr) c->value = cs.controls[i].value;
  }
  return 0;
}

}  // namespace gyrod::capture
