// Opt-in test of the real backend on real hardware: runs where /dev/video* exists and
// skips (exit 77, ctest's SKIP_RETURN_CODE) elsewhere. It streams from the first
// video-capture device (or $GYROD_HW_DEVICE) through the kernel syscalls, exactly as
// the box does; like gyrod it switches the camera's automatic modes off.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "capture/kernel_device_io.hpp"
#include "capture/open_capture.hpp"
#include "capture/v4l2_camera.hpp"
#include "core/error.hpp"

namespace gyrod::capture {
namespace {

std::string g_device;

std::string find_capture_device() {
  if (const char* chosen = std::getenv("GYROD_HW_DEVICE"); chosen != nullptr && *chosen != '\0') return chosen;
  std::vector<std::string> nodes;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("video", 0) == 0) nodes.push_back(entry.path().string());
  }
  std::sort(nodes.begin(), nodes.end());
  KernelDeviceIo io;
  for (const auto& node : nodes) {
    try {
      V4l2Camera camera(io, node, {});
      return node;  // a streaming video-capture node
    } catch (const std::exception& e) {
      std::fprintf(stderr, "v4l2_hardware_test: %s: %s\n", node.c_str(), e.what());
    }
  }
  return {};
}

TEST(V4l2Hardware, StreamsThroughTheKernelWithHonestTimestampsAndSequences) {
  CaptureOptions options;
  options.log = [](LogLevel level, std::string_view message) {
    std::fprintf(stderr, "%s: %.*s\n", std::string(to_string(level)).c_str(), static_cast<int>(message.size()),
                 message.data());
  };
  auto capture = open_capture("v4l2:" + g_device, options);
  Frame frame;
  std::int64_t frames = 0;
  std::int64_t last_sequence = -1;
  double last_t = -1.0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while (frames < 50 && std::chrono::steady_clock::now() < deadline) {
    if (capture->pop(frame, std::chrono::milliseconds(500)) != PopResult::frame) continue;
    EXPECT_GT(frame.sequence(), last_sequence);
    EXPECT_GT(frame.timestamp_s(), last_t);
    EXPECT_EQ(frame.grey().type(), CV_8UC1);
    EXPECT_GT(frame.grey().cols, 0);
    last_sequence = frame.sequence();
    last_t = frame.timestamp_s();
    ++frames;
  }
  frame.release();
  const auto info = capture->info();
  std::printf("%s\n", to_json(info).dump(2).c_str());
  const auto c = capture->counters();
  std::printf(
      "delivered %lld, lost %lld (gaps %lld, errors %lld, corrupt %lld, drops %lld), capture thread %.3f s CPU\n",
      static_cast<long long>(c.delivered), static_cast<long long>(c.lost), static_cast<long long>(c.sequence_gaps),
      static_cast<long long>(c.errors), static_cast<long long>(c.corrupt), static_cast<long long>(c.queue_drops),
      capture->thread_cpu_s());
  EXPECT_EQ(frames, 50) << "state " << to_string(capture->state());
  EXPECT_TRUE(info.valid);
  EXPECT_EQ(c.stray_buffers, 0);
}

}  // namespace
}  // namespace gyrod::capture

int main(int argc, char** argv) {
  gyrod::capture::g_device = gyrod::capture::find_capture_device();
  if (gyrod::capture::g_device.empty()) {
    std::printf("v4l2_hardware_test: no video-capture device (/dev/video*): skipped\n");
    return 77;
  }
  std::printf("v4l2_hardware_test: using %s\n", gyrod::capture::g_device.c_str());
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
