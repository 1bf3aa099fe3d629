// No allocation per frame after warm-up on the integrated path: the daemon in-process
// (Daemon: processing loop, socket server with a WATCH client, journal) around the
// shipped MeasurementPipeline on the `sim` source, paced `max`. This binary links the
// counting allocator (tests/support); allocations are counted on the processing thread,
// from frame kWarmUp on for kCounted frames: MeasurementPipeline::next (capture pop,
// grey view or MJPEG decode, readout, fit, the record), the loop's bookkeeping, the
// journal's and the socket's publishers (lock-free pushes), and the --stdout publisher
// (serialising the same record to /dev/null). Other threads are counted too and
// shown, not checked: with the `sim` source the simulator allocates twice per frame on
// the fake device's thread (its per-frame random streams), which a camera does not.
// With an MJPEG source, libturbojpeg's own buffers come from malloc, not operator new,
// and are not counted (its decode is measured by bench_capture_mjpeg_decode).
#include <cstdint>
#include <fstream>
#include <thread>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "capture/pixel_format.hpp"
#include "capture/unique_fd.hpp"
#include "config/config_loader.hpp"
#include "daemon/daemon.hpp"
#include "daemon/gpiod_led_backend.hpp"
#include "daemon/log.hpp"
#include "daemon/measurement_pipeline.hpp"
#include "daemon/publisher.hpp"
#include "tests/daemon/temp_dir.hpp"
#include "tests/daemon/test_client.hpp"
#include "tests/support/counting_allocator.hpp"
#include "tests/support/thread_sanitizer.hpp"

namespace gyrod::daemon {
namespace {

using namespace std::chrono_literals;

constexpr int kWarmUp = 150;   // frames: buffers faulted in, the readout locked on
constexpr int kCounted = 500;  // frames counted

// The shipped pipeline; opens and closes the counting window on the processing
// thread, and serialises each frame for --stdout too.
class CountingPipeline final : public Pipeline {
 public:
  CountingPipeline(const config::Config& config, bool mjpeg)
      : inner_(config,
               [mjpeg](capture::CaptureOptions& o) {
                 if (mjpeg) o.fake_formats = {capture::PixelFormat::mjpeg};
               }),
        null_(::open("/dev/null", O_WRONLY | O_CLOEXEC)),
        stream_(null_.get()) {}

  void start(Heartbeat& heartbeat) override { inner_.start(heartbeat); }
  StepResult next(std::chrono::milliseconds timeout, PipelineFrame& out) override {
    if (frames_ == kWarmUp && !counting_) open_window();
    const StepResult r = inner_.next(timeout, out);
    if (r == StepResult::frame) {
      stream_.frame(out.record);
      if (++frames_ == kWarmUp + kCounted) {
        close_window();
        counted_frames_ = kCounted;
      }
    } else if (r == StepResult::end_of_stream && counting_) {
      close_window();
    }
    return r;
  }
  void begin_measurement(const MeasurementSetup& setup) override { inner_.begin_measurement(setup); }
  FitFields end_measurement() override { return inner_.end_measurement(); }
  [[nodiscard]] SourceState source_state() const override { return inner_.source_state(); }
  [[nodiscard]] std::string describe_source() const override { return inner_.describe_source(); }
  void stop() override { inner_.stop(); }

  [[nodiscard]] int counted_frames() const { return counted_frames_; }
  [[nodiscard]] bool stdout_healthy() const { return stream_.healthy(); }
  // In the window: on the processing thread, and on all threads but the test's client.
  [[nodiscard]] long processing_allocations() const { return processing_allocations_; }
  [[nodiscard]] long all_allocations() const { return all_allocations_; }

 private:
  void open_window() {
    counting_ = true;
    processing_at_open_ = gyrod::testing::thread_allocation_count();
    all_at_open_ = gyrod::testing::allocation_count();
  }
  void close_window() {
    processing_allocations_ = static_cast<long>(gyrod::testing::thread_allocation_count() - processing_at_open_);
    all_allocations_ = static_cast<long>(gyrod::testing::allocation_count() - all_at_open_);
    counting_ = false;
  }

  MeasurementPipeline inner_;
  capture::UniqueFd null_;
  StreamPublisher stream_;
  int frames_ = 0;
  int counted_frames_ = 0;
  bool counting_ = false;
  std::uint64_t processing_at_open_ = 0;
  std::uint64_t all_at_open_ = 0;
  long processing_allocations_ = 0;
  long all_allocations_ = 0;
};

class SilentNotifier final : public Notifier {
 public:
  void notify(const std::string&) override {}
  [[nodiscard]] std::optional<std::chrono::microseconds> watchdog_interval() const override { return std::nullopt; }
};

struct Count {
  long processing = 0;
  long all_threads = 0;
  int frames = 0;
  std::int64_t client_frames = 0;
};

Count run(bool mjpeg) {
  testing::TempDir dir;
  const std::string path = dir / "gyrod.toml";
  // The simulator: duration for the window plus a second; tape-zero (period ~84 s).
  std::ofstream(path) << "[source]\nuri = \"sim\"\n[sim]\npreset = \"tape-zero\"\nspeed = \"max\"\nduration_s = "
                      << (kWarmUp + kCounted + 25) / 25.0 << "\n[camera]\nformat = \"" << (mjpeg ? "MJPG" : "GREY")
                      << "\"\n[socket]\npath = \"" << (dir / "gyrod.sock") << "\"\n[journal]\ndirectory = \""
                      << (dir / "state") << "\"\nfsync_interval_s = 0.2\n";
  const config::Config config = config::load_config_file(path);
  SilentNotifier notifier;
  auto pipeline = std::make_unique<CountingPipeline>(config, mjpeg);
  CountingPipeline& probe = *pipeline;
  Daemon daemon(DaemonOptions{config, false, true}, std::move(pipeline), std::make_unique<NoLedBackend>(), notifier);
  int status = -1;
  std::thread runner([&] { status = daemon.run(-1); });
  Count c;
  {
    const gyrod::testing::UncountedThreadScope not_gyrod;  // the test's own client
    testing::TestClient client(config.socket.path, 20000ms);
    client.send_line(R"({"class":"WATCH"})");
    while (const auto line = client.read_line(20000ms)) {
      if (line->find("\"class\":\"FRAME\"") != std::string::npos) ++c.client_frames;
    }
  }
  runner.join();
  EXPECT_EQ(status, 0);
  EXPECT_TRUE(probe.stdout_healthy());
  c.processing = probe.processing_allocations();
  c.all_threads = probe.all_allocations();
  c.frames = probe.counted_frames();
  return c;
}

class PipelineAllocations : public ::testing::TestWithParam<bool> {};

TEST_P(PipelineAllocations, NoneOnTheProcessingThreadAfterWarmUp) {
  if (GetParam()) {
    GYROD_SKIP_UNDER_TSAN("MJPEG adds decoding, not threads, to the GREY case (25 s)");
  }
  log::set_threshold(log::Level::warning);
  const Count c = run(GetParam());
  ASSERT_EQ(c.frames, kCounted) << "the window was not filled; the source ended early";
  EXPECT_GT(c.client_frames, kWarmUp) << "the socket client got no frames: nothing was published";
  EXPECT_EQ(c.processing, 0) << c.processing << " allocations in " << kCounted << " frames on the processing thread";
  std::printf("%s: %ld allocations on the processing thread, %ld on all threads in %d frames\n",
              GetParam() ? "MJPEG" : "GREY", c.processing, c.all_threads, c.frames);
}

INSTANTIATE_TEST_SUITE_P(Formats, PipelineAllocations, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& p) { return p.param ? "Mjpeg" : "Grey"; });

}  // namespace
}  // namespace gyrod::daemon
