// Opt-in test of the real backend on real hardware: runs only when $GYROD_HW_DEVICE
// names a camera (e.g. /dev/video0 or /dev/v4l/by-id/...), and skips (exit 77, ctest's
// SKIP_RETURN_CODE) otherwise: a developer's webcam is never touched unasked. It streams
// through the kernel syscalls exactly as the box does; like gyrod it switches the
// camera's automatic modes off, and afterwards puts back every control it changed.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include <fcntl.h>
#include <gtest/gtest.h>

#include "capture/camera_controls.hpp"
#include "capture/kernel_device_io.hpp"
#include "capture/open_capture.hpp"
#include "core/error.hpp"

namespace gyrod::capture {
namespace {

std::string g_device;

// Puts back the values the capture found, in reverse order of setting (manual values
// before their auto masters, which uvcvideo requires the other way round when locking).
void restore_controls(const std::string& device, const ControlReport& report) {
  const auto changed = [](const ControlOutcome& c) { return c.present && c.before && c.after != c.before; };
  if (std::none_of(report.controls.begin(), report.controls.end(), changed)) return;
  KernelDeviceIo io;
  const int fd = io.open(device.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) {
    ADD_FAILURE() << "cannot reopen " << device << " to restore its controls: " << std::strerror(errno);
    return;
  }
  for (auto it = report.controls.rbegin(); it != report.controls.rend(); ++it) {
    if (!changed(*it)) continue;
    v4l2_control control{it->id, *it->before};
    if (xioctl(io, fd, VIDIOC_S_CTRL, &control) != 0) {
      ADD_FAILURE() << "cannot restore " << it->name << " to " << *it->before << ": " << std::strerror(errno);
    } else {
      std::printf("restored %s to %d\n", it->name.c_str(), *it->before);
    }
  }
  io.close(fd);
}

TEST(V4l2Hardware, StreamsThroughTheKernelWithHonestTimestampsAndSequences) {
  CaptureOptions options;
  options.log = [](LogLevel level, std::string_view message) {
    std::fprintf(stderr, "%s: %.*s\n", std::string(to_string(level)).c_str(), static_cast<int>(message.size()),
                 message.data());
  };
  auto capture = open_capture("v4l2:" + g_device, options);
  struct Restore {  // also when an assertion ends the test early
    std::unique_ptr<Capture>& capture;
    ~Restore() {
      const ControlReport report = capture->info().controls;
      capture->stop();  // closes the device first
      restore_controls(g_device, report);
    }
  } restore{capture};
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
  const char* chosen = std::getenv("GYROD_HW_DEVICE");
  if (chosen == nullptr || *chosen == '\0') {
    std::printf("v4l2_hardware_test: set GYROD_HW_DEVICE=/dev/videoN to run it on a camera: skipped\n");
    return 77;
  }
  gyrod::capture::g_device = chosen;
  std::printf("v4l2_hardware_test: using %s\n", gyrod::capture::g_device.c_str());
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
