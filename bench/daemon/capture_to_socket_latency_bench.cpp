// bench_daemon_capture_to_socket_latency: the target "capture-to-socket latency p99
// <= 5 ms at 25 fps". The daemon's own classes in-process, as gyrod_main wires them:
// Daemon (processing loop, socket server, journal) around the MeasurementPipeline
// (fake V4L2 device -> capture thread -> readout -> fitter), and a client on the real
// Unix socket that WATCHes every frame. The fake device replays a native 640x480 GREY
// recording of a simulated gyro measurement at 25 fps (real-time pacing) and stamps
// each buffer with CLOCK_MONOTONIC when it fills it, as a camera's driver does at the
// end of a frame; latency = the client's recv() of that frame's FRAME record minus
// that stamp. Two runs: GREY as recorded, and MJPEG (the fake device encodes each
// frame, as a UVC webcam sends it; gyrod decodes it on the processing thread).
// Also shown: stamp -> the processing thread done with the frame (readout and fit).
//   bench_daemon_capture_to_socket_latency [seconds] [clients]   (default 30 s, 1)
// Pin everything to one core with: taskset -c 1 bench_daemon_capture_to_socket_latency
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "bench/daemon/daemon_bench_support.hpp"
#include "capture/pixel_format.hpp"
#include "config/config_loader.hpp"
#include "daemon/daemon.hpp"
#include "daemon/gpiod_led_backend.hpp"
#include "daemon/log.hpp"
#include "daemon/measurement_pipeline.hpp"

namespace {

using namespace gyrod;
using namespace gyrod::daemon;
using namespace gyrod::daemon::bench;

double monotonic_s() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The shipped pipeline, and per frame (by seq) the buffer's stamp and the time the
// processing thread was done with it. Everything else is forwarded untouched.
class ProbedPipeline final : public Pipeline {
 public:
  ProbedPipeline(const config::Config& config, bool mjpeg, std::vector<double>& stamp_s,
                 std::vector<double>& processed_s)
      : inner_(config,
               [mjpeg](capture::CaptureOptions& o) {
                 o.fake_timestamps = capture::FakeTimestamps::clock;
                 if (mjpeg) o.fake_formats = {capture::PixelFormat::mjpeg};
               }),
        stamp_s_(stamp_s),
        processed_s_(processed_s) {}

  void start(Heartbeat& heartbeat) override { inner_.start(heartbeat); }
  StepResult next(std::chrono::milliseconds timeout, PipelineFrame& out) override {
    const StepResult r = inner_.next(timeout, out);
    const auto seq = static_cast<std::size_t>(out.record.seq);
    if (r == StepResult::frame && out.record.t_s && inner_.measurement_origin_s() && seq < stamp_s_.size()) {
      processed_s_[seq] = monotonic_s();
      stamp_s_[seq] = *inner_.measurement_origin_s() + *out.record.t_s;
    }
    return r;
  }
  void begin_measurement(const MeasurementSetup& setup) override { inner_.begin_measurement(setup); }
  FitFields end_measurement() override { return inner_.end_measurement(); }
  [[nodiscard]] SourceState source_state() const override { return inner_.source_state(); }
  [[nodiscard]] std::string describe_source() const override { return inner_.describe_source(); }
  void stop() override { inner_.stop(); }

 private:
  MeasurementPipeline inner_;
  std::vector<double>& stamp_s_;
  std::vector<double>& processed_s_;
};

class SilentNotifier final : public Notifier {
 public:
  void notify(const std::string&) override {}
  [[nodiscard]] std::optional<std::chrono::microseconds> watchdog_interval() const override { return std::nullopt; }
};

struct Run {
  std::vector<double> total_ms;      // stamp -> client recv
  std::vector<double> processed_ms;  // stamp -> processing thread done
  long long frames = 0;
  int status = -1;
  std::vector<std::pair<double, std::size_t>> worst;  // (stamp -> client recv ms, seq), the 5 slowest
};

Run run(const std::filesystem::path& dir, const std::filesystem::path& recording, std::int64_t frames, bool mjpeg,
        int clients) {
  const auto params = bench_simulation(frames);
  const auto config_path = write_config(
      dir, params.scene,
      "[source]\nuri = \"replay:" + recording.string() + "\"\nspeed = \"realtime\"\n[camera]\nformat = \"MJPG\"\n");
  const config::Config config = config::load_config_file(config_path.string());
  const auto n = static_cast<std::size_t>(frames) + 16;
  std::vector<double> stamp_s(n, 0.0);
  std::vector<double> processed_s(n, 0.0);
  std::vector<double> received_s(n, 0.0);
  SilentNotifier notifier;
  Daemon daemon(DaemonOptions{config, false, true},
                std::make_unique<ProbedPipeline>(config, mjpeg, stamp_s, processed_s), std::make_unique<NoLedBackend>(),
                notifier);
  Run result;
  std::thread runner([&] { result.status = daemon.run(-1); });

  std::vector<gyrod::capture::UniqueFd> fds;
  for (int i = 0; i < clients; ++i) {
    fds.push_back(connect_and_watch(config.socket.path, std::chrono::seconds(20)));
  }
  // One thread reads every client; client 0's receive times are the figure.
  std::vector<pollfd> polls;
  for (const auto& fd : fds) polls.push_back({fd.get(), POLLIN, 0});
  std::string line;
  line.reserve(8192);
  std::vector<char> buffer(1 << 16);
  std::size_t open = polls.size();
  while (open > 0) {
    if (::poll(polls.data(), polls.size(), 1000) <= 0) continue;
    const double now = monotonic_s();
    for (std::size_t i = 0; i < polls.size(); ++i) {
      if (polls[i].fd < 0 || (polls[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      const ssize_t got = ::recv(polls[i].fd, buffer.data(), buffer.size(), MSG_DONTWAIT);
      if (got <= 0) {
        polls[i].fd = -1;
        --open;
        continue;
      }
      if (i != 0) continue;
      for (ssize_t k = 0; k < got; ++k) {
        if (buffer[static_cast<std::size_t>(k)] != '\n') {
          line.push_back(buffer[static_cast<std::size_t>(k)]);
          continue;
        }
        if (line.find("\"class\":\"FRAME\"") != std::string::npos) {
          const auto seq = integer_field(line, "seq");
          if (seq && *seq >= 0 && static_cast<std::size_t>(*seq) < n) received_s[static_cast<std::size_t>(*seq)] = now;
        }
        line.clear();
      }
    }
  }
  runner.join();
  // The first second is the warm-up (first buffers faulted in, the fitter's start).
  for (std::size_t i = 25; i < n; ++i) {
    if (stamp_s[i] == 0.0 || received_s[i] == 0.0) continue;
    result.total_ms.push_back(1e3 * (received_s[i] - stamp_s[i]));
    result.processed_ms.push_back(1e3 * (processed_s[i] - stamp_s[i]));
    result.worst.emplace_back(result.total_ms.back(), i);
  }
  std::sort(result.worst.begin(), result.worst.end(), std::greater<>());
  if (result.worst.size() > 5) result.worst.resize(5);
  result.frames = static_cast<long long>(result.total_ms.size());
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 30.0;
  const int clients = argc > 2 ? std::atoi(argv[2]) : 1;
  if (seconds < 5.0 || clients < 1) {
    std::fprintf(stderr, "usage: bench_daemon_capture_to_socket_latency [seconds >= 5, default 30] [clients >= 1]\n");
    return 2;
  }
  ::unsetenv("NOTIFY_SOCKET");
  log::set_threshold(log::Level::warning);
  ScratchDir dir("latency");
  const auto frames = static_cast<std::int64_t>(seconds * 25.0);
  const auto recording = dir.path() / "gyro.gyrodrec";
  write_sim_recording(recording, bench_simulation(frames));

  cpu_set_t set;
  CPU_ZERO(&set);
  const bool pinned = ::sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) == 1;
  std::printf("in-process Daemon + MeasurementPipeline, %d WATCH client(s), 25 fps replay of a 640x480 GREY\n",
              clients);
  std::printf("recording, %.0f s; %s; latency from the fake device's CLOCK_MONOTONIC buffer stamp\n", seconds,
              pinned ? "everything pinned to one CPU" : "not pinned");
  std::printf("%-6s %7s %7s | %-28s | %-28s\n", "format", "status", "frames", "stamp -> client recv, ms",
              "stamp -> processed, ms");
  std::printf("%-6s %7s %7s | %8s %8s %8s   | %8s %8s %8s\n", "", "", "", "p50", "p99", "max", "p50", "p99", "max");
  double worst_p99 = 0;
  bool ok = true;
  for (const bool mjpeg : {false, true}) {
    Run r = run(dir.path(), recording, frames, mjpeg, clients);
    const double p99 = quantile(r.total_ms, 0.99);
    worst_p99 = std::max(worst_p99, p99);
    std::printf("%-6s %7d %7lld | %8.3f %8.3f %8.3f   | %8.3f %8.3f %8.3f\n", mjpeg ? "MJPG" : "GREY", r.status,
                r.frames, quantile(r.total_ms, 0.5), p99, quantile(r.total_ms, 1.0), quantile(r.processed_ms, 0.5),
                quantile(r.processed_ms, 0.99), quantile(r.processed_ms, 1.0));
    ok = ok && r.status == 0 && r.frames > frames / 2;
    std::printf("       slowest frames (seq: ms):");
    for (const auto& [ms, seq] : r.worst) std::printf(" %zu: %.2f", seq, ms);
    std::printf("\n");
  }
  std::printf("capture-to-socket latency p99 at 25 fps: %.3f ms (worse format); target (issue 7) <= 5 ms: %s\n",
              worst_p99, worst_p99 <= 5.0 ? "met" : "MISSED");
  return ok ? 0 : 1;
}
