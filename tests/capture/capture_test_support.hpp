#pragma once
// Helpers shared by the capture tests: a synthetic frame source whose pixels say which
// frame they are, a thread-safe log collector, temporary directories and a capture
// built straight on a FakeV4l2Device.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "capture/capture.hpp"
#include "capture/fake_v4l2_device.hpp"
#include "capture/frame_source.hpp"
#include "capture/log.hpp"

namespace gyrod::capture::testing {

/// GREY frames of width x height: the first 8 bytes are the frame index (little
/// endian), every other pixel is (index * 7 + x + 3 * y) mod 256. Frame i has sequence
/// i (plus the skips listed) and timestamp t0 + i / fps.
class PatternSource final : public FrameSource {
 public:
  PatternSource(std::int64_t count, std::uint32_t width = 64, std::uint32_t height = 48, double fps = 25.0,
                std::int64_t t0_us = 1'000'000);
  /// Frames with index >= `from` get `by` added to their sequence numbers (a gap the source itself had).
  void skip_sequence(std::int64_t from, std::int64_t by) { skips_.push_back({from, by}); }

  [[nodiscard]] FrameFormat format() const override { return format_; }
  [[nodiscard]] double nominal_fps() const override { return fps_; }
  bool next(SourceFrame& frame) override;
  [[nodiscard]] std::string describe() const override { return "test pattern"; }

  [[nodiscard]] std::int64_t timestamp_us(std::int64_t index) const;
  static std::uint8_t pixel(std::int64_t index, int x, int y) {
    return static_cast<std::uint8_t>((index * 7 + x + 3 * y) & 0xFF);
  }
  /// The index written into a GREY (or YUYV luma) image.
  static std::int64_t index_of(const cv::Mat& grey);

 private:
  std::int64_t count_;
  FrameFormat format_;
  double fps_;
  std::int64_t t0_us_;
  std::int64_t next_ = 0;
  std::vector<std::pair<std::int64_t, std::int64_t>> skips_;
};

class LogCollector {
 public:
  LogSink sink();
  [[nodiscard]] std::vector<std::string> lines() const;
  [[nodiscard]] bool contains(const std::string& text) const;
  [[nodiscard]] std::string dump() const;

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> lines_;
};

/// Records every state change (thread-safe).
class StateLog {
 public:
  StateCallback callback();
  [[nodiscard]] std::vector<CaptureState> states() const;
  [[nodiscard]] bool saw(CaptureState state) const;

 private:
  mutable std::mutex mutex_;
  std::vector<CaptureState> states_;
};

/// A fresh empty directory under the test temp dir, removed on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Tuning that keeps fault tests short.
CaptureTuning fast_tuning();

struct FakeCapture {
  FakeV4l2Device* device = nullptr;  // owned by capture
  std::unique_ptr<Capture> capture;
};

FakeCapture make_fake_capture(std::unique_ptr<FrameSource> source, FakeDeviceConfig config, CaptureSettings settings);

/// Pops until `ended` or `timeout_s`; calls `on_frame` for each frame (frames released after).
template <typename F>
PopResult drain(Capture& capture, double timeout_s, F&& on_frame) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  Frame frame;
  while (std::chrono::steady_clock::now() < deadline) {
    const PopResult r = capture.pop(frame, std::chrono::milliseconds(100));
    if (r == PopResult::ended) return r;
    if (r == PopResult::frame) on_frame(frame);
  }
  return PopResult::timeout;
}

}  // namespace gyrod::capture::testing
