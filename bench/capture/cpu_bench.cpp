// Capture thread CPU at 25 fps (target: <= 1 % of one core), measured with the
// thread's own CPU clock (pthread_getcpuclockid / CLOCK_THREAD_CPUTIME_ID) while a fake
// V4L2 device delivers 640x480 frames paced in real time and a consumer takes them.
// The fake's driver thread (the "kernel" side) is not counted, as on the box.
//   bench_capture_cpu [seconds]   (default 10 per format)
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "bench_support.hpp"
#include "capture/capture.hpp"
#include "capture/fake_v4l2_device.hpp"

namespace {

using namespace gyrod::capture;

void run(PixelFormat format, double seconds, const std::vector<cv::Mat>& frames) {
  const double fps = 25.0;
  FakeDeviceConfig device;
  device.pacing = Pacing::realtime();
  device.timestamps = FakeTimestamps::clock;
  device.formats = {format};
  CaptureSettings settings;
  settings.device_path = device.path;
  settings.source = "bench";
  settings.camera.format = format;
  const auto frame_count = static_cast<std::int64_t>(seconds * fps) + 50;
  auto fake = std::make_unique<FakeV4l2Device>(std::make_unique<bench::CycledSource>(frames, frame_count, fps), device);
  Capture capture(std::move(fake), settings);
  Frame frame;
  // Warm up: open, negotiate, first frames.
  for (int i = 0; i < 10;) i += capture.pop(frame, std::chrono::seconds(2)) == PopResult::frame ? 1 : 0;
  const double cpu0 = capture.thread_cpu_s();
  const auto wall0 = std::chrono::steady_clock::now();
  std::int64_t delivered = 0;
  while (std::chrono::steady_clock::now() - wall0 < std::chrono::duration<double>(seconds)) {
    if (capture.pop(frame, std::chrono::milliseconds(200)) == PopResult::frame) ++delivered;
  }
  const double cpu = capture.thread_cpu_s() - cpu0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  frame.release();
  const auto c = capture.counters();
  std::printf(
      "capture thread CPU, %s 640x480 at %.0f fps, real-time pacing: %.3f %% of one core "
      "(%.1f us per frame; %lld frames in %.1f s, %lld lost)  target <= 1 %%\n",
      std::string(to_string(format)).c_str(), fps, 100.0 * cpu / wall,
      1e6 * cpu / static_cast<double>(std::max<std::int64_t>(1, delivered)), static_cast<long long>(delivered), wall,
      static_cast<long long>(c.lost));
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 10.0;
  if (!(seconds > 0.0)) {
    std::fprintf(stderr, "usage: bench_capture_cpu [seconds per format, default 10]\n");
    return 2;
  }
  const auto frames = bench::simulator_frames(8);
  run(PixelFormat::grey, seconds, frames);
  run(PixelFormat::mjpeg, seconds, frames);
  return 0;
}
