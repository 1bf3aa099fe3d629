// The fake device's controls follow the kernel's rules: enumeration, clamping and
// rounding, menus with skipped items, read-only controls, uvcvideo's master/slave rule.
#include "capture/fake_controls.hpp"

#include <cerrno>
#include <cstring>

#include <gtest/gtest.h>

namespace gyrod::capture {
namespace {

int set_one(FakeControls& c, std::uint32_t id, std::int32_t value, std::int32_t* read_back = nullptr) {
  v4l2_ext_control x{};
  x.id = id;
  x.value = value;
  v4l2_ext_controls cs{};
  cs.which = V4L2_CTRL_WHICH_CUR_VAL;
  cs.count = 1;
  cs.controls = &x;
  const int r = c.set_ext(cs, false);
  if (read_back != nullptr) *read_back = x.value;
  return r;
}

TEST(FakeControls, EnumeratesInIdOrderWithNextCtrl) {
  FakeControls c(uvc_webcam_controls());
  std::vector<std::uint32_t> ids;
  v4l2_query_ext_ctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  while (c.query_ext(q) == 0) {
    ids.push_back(q.id);
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
  EXPECT_EQ(ids.size(), uvc_webcam_controls().size());
  EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));
  v4l2_queryctrl legacy{};
  legacy.id = V4L2_CID_EXPOSURE_ABSOLUTE;
  ASSERT_EQ(c.query(legacy), 0);
  EXPECT_STREQ(reinterpret_cast<const char*>(legacy.name), "Exposure Time, Absolute");
  EXPECT_NE(legacy.flags & V4L2_CTRL_FLAG_INACTIVE, 0U);  // auto exposure is on
  legacy.id = V4L2_CID_AUTOGAIN;
  EXPECT_EQ(c.query(legacy), EINVAL);
}

TEST(FakeControls, MenusSkipWhatTheCameraLacks) {
  FakeControls c(uvc_webcam_controls());
  v4l2_querymenu m{};
  m.id = V4L2_CID_EXPOSURE_AUTO;
  m.index = V4L2_EXPOSURE_MANUAL;
  ASSERT_EQ(c.query_menu(m), 0);
  EXPECT_STREQ(reinterpret_cast<const char*>(m.name), "Manual Mode");
  m.index = V4L2_EXPOSURE_AUTO;
  EXPECT_EQ(c.query_menu(m), EINVAL);
  EXPECT_EQ(set_one(c, V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_SHUTTER_PRIORITY), EINVAL);
  EXPECT_EQ(c.value(V4L2_CID_EXPOSURE_AUTO), 3);
}

TEST(FakeControls, ManualValuesAreRefusedWhileTheirAutoMasterIsOn) {
  FakeControls c(uvc_webcam_controls());
  EXPECT_EQ(set_one(c, V4L2_CID_EXPOSURE_ABSOLUTE, 100), EACCES);
  // Master and value in one call, master first, is accepted (uvcvideo looks at the call).
  v4l2_ext_control both[2] = {};
  both[0].id = V4L2_CID_EXPOSURE_AUTO;
  both[0].value = V4L2_EXPOSURE_MANUAL;
  both[1].id = V4L2_CID_EXPOSURE_ABSOLUTE;
  both[1].value = 100;
  v4l2_ext_controls cs{};
  cs.which = V4L2_CTRL_WHICH_CUR_VAL;
  cs.count = 2;
  cs.controls = both;
  ASSERT_EQ(c.set_ext(cs, false), 0);
  EXPECT_EQ(c.value(V4L2_CID_EXPOSURE_ABSOLUTE), 100);
}

TEST(FakeControls, IntegersAreClampedAndRoundedToTheStep) {
  FakeControls c(uvc_webcam_controls());
  ASSERT_EQ(set_one(c, V4L2_CID_FOCUS_AUTO, 0), 0);
  std::int32_t v = 0;
  ASSERT_EQ(set_one(c, V4L2_CID_FOCUS_ABSOLUTE, 52, &v), 0);
  EXPECT_EQ(v, 50);
  ASSERT_EQ(set_one(c, V4L2_CID_FOCUS_ABSOLUTE, 9999, &v), 0);
  EXPECT_EQ(v, 250);
  ASSERT_EQ(set_one(c, V4L2_CID_BRIGHTNESS, -5, &v), 0);
  EXPECT_EQ(v, 0);
  ASSERT_EQ(set_one(c, V4L2_CID_FOCUS_AUTO, 7, &v), 0);  // booleans become 0/1
  EXPECT_EQ(v, 1);
}

TEST(FakeControls, AFailedSetChangesNothingAndSaysSo) {
  FakeControls c(uvc_webcam_controls());
  v4l2_ext_control two[2] = {};
  two[0].id = V4L2_CID_BRIGHTNESS;
  two[0].value = 10;
  two[1].id = 0x00ABCDEF;  // unknown
  v4l2_ext_controls cs{};
  cs.which = V4L2_CTRL_WHICH_CUR_VAL;
  cs.count = 2;
  cs.controls = two;
  EXPECT_EQ(c.set_ext(cs, false), EINVAL);
  EXPECT_EQ(cs.error_idx, 2U);  // == count: validation failed, nothing changed
  EXPECT_EQ(c.value(V4L2_CID_BRIGHTNESS), 128);
  EXPECT_EQ(c.set_ext(cs, true), EINVAL);
  EXPECT_EQ(cs.error_idx, 1U);  // TRY names the bad one
  std::vector<FakeControl> ro = uvc_webcam_controls();
  ro[0].flags |= V4L2_CTRL_FLAG_READ_ONLY;
  FakeControls r(ro);
  EXPECT_EQ(set_one(r, ro[0].id, 1), EACCES);
  ASSERT_EQ(set_one(c, V4L2_CID_BRIGHTNESS, 10), 0);
  c.reset();
  EXPECT_EQ(c.value(V4L2_CID_BRIGHTNESS), 128);
}

}  // namespace
}  // namespace gyrod::capture
