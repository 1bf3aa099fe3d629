// bench_daemon_long_run_rss: the target "RSS <= 64 MiB after a simulated 2-hour
// measurement". The shipped gyrod as the service runs it (socket with one WATCH client
// reading every frame, journal on) on the `sim` source: 7200 s of the gyro set at
// 25 fps = 180,000 frames, paced `max`; the fitter is sized for 2 h (its default,
// fit_config.hpp). A recording of that length would be 55 GB, so the simulator renders
// the frames (on the fake device's thread, ~1 ms each): its memory is in the figure.
// VmRSS and VmHWM from /proc/PID/status along the way, ru_maxrss from wait4 at the end;
// VmRSS split into RssAnon (gyrod's own memory: heap, stacks, frame buffers, the fit's
// samples) and RssFile (mapped files: the pages of the ~30 shared libraries gyrod links;
// OpenCV's imgcodecs and videoio, ~250 more, live in a module gyrod loads only for
// video replays, capture/media_module.hpp).
//   bench_daemon_long_run_rss [frames]   (default 180000; ~4 min on this machine)
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include "bench/daemon/daemon_bench_support.hpp"

namespace {

using namespace gyrod::daemon::bench;
using Clock = std::chrono::steady_clock;

double mib(long kib) {
  return static_cast<double>(kib) / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
  const long long target_frames = argc > 1 ? std::atoll(argv[1]) : 180000;
  if (target_frames < 1000) {
    std::fprintf(stderr, "usage: bench_daemon_long_run_rss [frames >= 1000, default 180000]\n");
    return 2;
  }
  ScratchDir dir("long-run-rss");
  const auto params = bench_simulation(target_frames);
  char sim[256];
  std::snprintf(sim, sizeof sim,
                "[source]\nuri = \"sim\"\n[sim]\npreset = \"gyro\"\nspeed = \"max\"\nduration_s = %.3f\nfps = 25.0\n",
                params.timing.duration_s);
  const auto config = write_config(dir.path(), params.scene, sim);
  const auto t0 = Clock::now();
  GyrodProcess gyrod({"--config", config.string()}, (dir.path() / "gyrod.stdout").string(),
                     (dir.path() / "gyrod.stderr").string(), std::nullopt);
  auto client = connect_and_watch((dir.path() / "gyrod.sock").string(), std::chrono::seconds(20));
  std::atomic<long long> frames{0};
  std::atomic<bool> summary{false};
  std::thread reader([&] {
    char buffer[1 << 16];
    StreamCounter frame_records("\"class\":\"FRAME\"");
    StreamCounter summary_records("\"class\":\"SUMMARY\"");
    for (;;) {
      const ssize_t n = ::recv(client.get(), buffer, sizeof buffer, 0);
      if (n <= 0) break;
      const std::string_view chunk(buffer, static_cast<std::size_t>(n));
      frames.fetch_add(frame_records.feed(chunk), std::memory_order_relaxed);
      if (summary_records.feed(chunk) > 0) summary = true;
    }
  });

  std::printf("gyrod (service: socket, journal, 1 WATCH client), sim source, gyro set, %lld frames at max pacing\n",
              target_frames);
  std::printf("%10s %10s %12s %12s %12s %12s %8s\n", "wall s", "frames", "VmRSS MiB", "VmHWM MiB", "RssAnon MiB",
              "RssFile MiB", "fps");
  ProcMemory last{};
  long long next_report = 0;
  long long frames_before = 0;
  auto last_report = Clock::now();
  for (;;) {
    const auto m = process_memory(gyrod.pid());
    if (!m || m->rss_kib == 0) break;  // exited (a zombie has no VmRSS)
    last = *m;
    const long long n = frames.load();
    if (n >= next_report) {
      const auto now = Clock::now();
      const double dt = std::chrono::duration<double>(now - last_report).count();
      std::printf("%10.1f %10lld %12.1f %12.1f %12.1f %12.1f %8.0f\n", std::chrono::duration<double>(now - t0).count(),
                  n, mib(m->rss_kib), mib(m->hwm_kib), mib(m->anon_kib), mib(m->file_kib),
                  dt > 0 ? static_cast<double>(n - frames_before) / dt : 0.0);
      std::fflush(stdout);
      next_report = n + target_frames / 10;
      frames_before = n;
      last_report = now;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  rusage usage{};
  const int status = gyrod.wait(&usage);
  reader.join();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double peak_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;
  std::printf("%10.1f %10lld %12.1f %12.1f %12.1f %12.1f   (last sample before the exit)\n", wall, frames.load(),
              mib(last.rss_kib), mib(last.hwm_kib), mib(last.anon_kib), mib(last.file_kib));
  std::printf("exit status %d, SUMMARY %s, %lld frames received\n", status, summary.load() ? "received" : "MISSING",
              frames.load());
  std::printf("peak RSS over the whole run (ru_maxrss): %.1f MiB; target (issue 7) <= 64 MiB: %s\n", peak_mib,
              peak_mib <= 64.0 ? "met" : "MISSED");
  std::printf("of it at the end: %.1f MiB gyrod's own (RssAnon), %.1f MiB mapped library pages (RssFile)\n",
              mib(last.anon_kib), mib(last.file_kib));
  return status == 0 && summary.load() ? 0 : 1;
}
