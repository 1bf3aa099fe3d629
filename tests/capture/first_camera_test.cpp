// v4l2:auto: which device the first camera is, from a stand-in for /dev/v4l/by-id.
#include "capture/first_camera.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "capture/open_capture.hpp"
#include "core/error.hpp"
#include "tests/capture/capture_test_support.hpp"

namespace gyrod::capture {
namespace {

void touch(const std::filesystem::path& path) {
  std::ofstream(path) << "";
}

TEST(FirstCamera, PrefersTheFirstCaptureNodeByName) {
  const testing::TempDir by_id;
  // A UVC camera has a capture node (index0) and a metadata node (index1).
  touch(by_id.path() / "usb-Aaa_Meta-video-index1");
  touch(by_id.path() / "usb-Zed_Cam_123-video-index0");
  touch(by_id.path() / "usb-Logitech_C920_456-video-index0");
  EXPECT_EQ(first_camera_path(by_id.path()), (by_id.path() / "usb-Logitech_C920_456-video-index0").string());
}

TEST(FirstCamera, TakesAnyEntryWhenNoneIsACaptureNode) {
  const testing::TempDir by_id;
  touch(by_id.path() / "platform-csi-video");
  EXPECT_EQ(first_camera_path(by_id.path()), (by_id.path() / "platform-csi-video").string());
}

TEST(FirstCamera, FallsBackToVideo0WithoutByIdCameras) {
  const testing::TempDir empty;
  EXPECT_EQ(first_camera_path(empty.path()), "/dev/video0");
  EXPECT_EQ(first_camera_path(empty.path() / "absent"), "/dev/video0");
  EXPECT_EQ(first_camera_path(empty.path() / "absent", "/dev/video7"), "/dev/video7");
}

TEST(FirstCamera, ParsesAsACameraResolvedLater) {
  const SourceSpec spec = parse_source("v4l2:auto");
  EXPECT_EQ(spec.kind, SourceSpec::Kind::v4l2);
  EXPECT_EQ(spec.path, kFirstCamera);
  EXPECT_THROW((void)parse_source("v4l2:automatic"), InputError);
}

}  // namespace
}  // namespace gyrod::capture
