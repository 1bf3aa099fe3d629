// Replay speed with `max` pacing (target: >= 3000 fps for GREY): a native
// 640x480 GREY recording replayed through the fake V4L2 device and the whole capture
// path (checks, queue, grey view, buffer return), frames counted by the consumer.
// Also shown: a PGM image-sequence directory, and the capture path alone (frames from
// memory).
//   bench_capture_replay [frames]   (default 1500; writes them to a temporary directory)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>

#include <unistd.h>

#include "bench_support.hpp"
#include "capture/fake_v4l2_device.hpp"
#include "capture/image_sequence_writer.hpp"
#include "capture/open_capture.hpp"
#include "capture/recording_writer.hpp"

namespace {

using namespace gyrod::capture;
using Clock = std::chrono::steady_clock;

double frames_per_s(Capture& capture, std::int64_t expected) {
  Frame frame;
  std::int64_t n = 0;
  const auto t0 = Clock::now();
  while (capture.pop(frame, std::chrono::seconds(10)) == PopResult::frame) ++n;
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (n != expected)
    std::fprintf(stderr, "warning: %lld of %lld frames delivered\n", static_cast<long long>(n),
                 static_cast<long long>(expected));
  return static_cast<double>(n) / s;
}

}  // namespace

int main(int argc, char** argv) {
  const std::int64_t count = argc > 1 ? std::atoll(argv[1]) : 1500;
  if (count < 100) {
    std::fprintf(stderr, "usage: bench_capture_replay [frames >= 100, default 1500]\n");
    return 2;
  }
  const auto images = bench::simulator_frames(16);
  std::random_device rd;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gyrod-bench-replay-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  const auto recording = dir / "run.gyrodrec";
  {
    recording::Writer writer(recording, {{"bench", true}}, 0.0);
    RawBuffer raw;
    raw.format = packed_format(PixelFormat::grey, 640, 480);
    raw.flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
    for (std::int64_t i = 0; i < count; ++i) {
      const cv::Mat& image = images[static_cast<std::size_t>(i) % images.size()];
      raw.bytes = std::span<const std::uint8_t>(image.data, image.total());
      raw.sequence = i;
      raw.device_sequence = static_cast<std::uint32_t>(i);
      raw.timestamp_us = i * 40000;
      writer.append(raw);
    }
  }
  const std::int64_t sequence_frames = std::min<std::int64_t>(count, 500);
  {
    image_sequence::Writer writer(dir / "seq", image_sequence::ImageFormat::pgm);
    for (std::int64_t i = 0; i < sequence_frames; ++i) {
      writer.write(images[static_cast<std::size_t>(i) % images.size()], i, static_cast<double>(i) * 0.04);
    }
  }
  CaptureOptions options;
  options.pacing = Pacing::as_fast_as_possible();
  std::vector<double> fps;
  for (int pass = 0; pass < 3; ++pass) {  // the first pass may read from disk, the others from the page cache
    auto capture = open_capture("replay:" + recording.string(), options);
    fps.push_back(frames_per_s(*capture, count));
  }
  std::printf(
      "replay, max pacing, native GREY 640x480 recording: %.0f fps (median of 3 passes of %lld frames)  "
      "target >= 3000 fps\n",
      bench::quantile(fps, 0.5), static_cast<long long>(count));
  {
    auto capture = open_capture("replay:" + (dir / "seq").string(), options);
    std::printf("replay, max pacing, PGM image sequence 640x480: %.0f fps (%lld frames)\n",
                frames_per_s(*capture, sequence_frames), static_cast<long long>(sequence_frames));
  }
  {
    FakeDeviceConfig device;
    device.pacing = Pacing::as_fast_as_possible();
    CaptureSettings settings;
    settings.device_path = device.path;
    settings.overflow = OverflowPolicy::block;
    Capture capture(
        std::make_unique<FakeV4l2Device>(std::make_unique<bench::CycledSource>(images, count, 25.0), device), settings);
    std::printf("capture path alone (frames from memory), GREY 640x480: %.0f fps\n", frames_per_s(capture, count));
  }
  std::filesystem::remove_all(dir);
  return 0;
}
