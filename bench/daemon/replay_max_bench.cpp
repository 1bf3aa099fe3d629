// bench_daemon_replay_max: the target "replay `max` >= 1500 fps end to end for 640x480
// GREY recordings". The shipped gyrod, exactly as the acceptance checks call it:
//   gyrod --config FILE --replay REC --speed max --stdout
// on a native GREY 640x480 recording of a simulated gyro measurement (rendered first,
// capture/recording_writer.hpp), with stdout a pipe this bench drains. Timed from the
// spawn to the exit (start-up and the final SUMMARY included) and, steady state, from
// the first FRAME record to the last. Three passes: the first may read from disk.
//   bench_daemon_replay_max [frames]   (default 3000, ~0.9 GB in $TMPDIR while it runs)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <poll.h>
#include <unistd.h>

#include "bench/daemon/daemon_bench_support.hpp"

namespace {

using namespace gyrod::daemon::bench;
using Clock = std::chrono::steady_clock;

struct Pass {
  int status = -1;
  long long frames = 0;
  bool summary = false;
  double wall_s = 0;
  double steady_s = 0;
  double startup_s = 0;   // spawn -> first FRAME record
  double teardown_s = 0;  // last FRAME record -> exit reaped
  double cpu_s = 0;
};

Pass run_once(const std::filesystem::path& dir, const std::filesystem::path& config,
              const std::filesystem::path& recording) {
  Pass p;
  const auto t0 = Clock::now();
  GyrodProcess gyrod({"--config", config.string(), "--replay", recording.string(), "--speed", "max", "--stdout"}, "",
                     (dir / "gyrod.stderr").string(), std::nullopt);
  std::string out;
  out.reserve(8 << 20);
  char buffer[1 << 16];
  std::optional<Clock::time_point> first_frame;
  Clock::time_point last_frame;
  for (;;) {
    const ssize_t n = ::read(gyrod.stdout_fd(), buffer, sizeof buffer);
    if (n <= 0) break;
    const auto now = Clock::now();
    const std::string_view chunk(buffer, static_cast<std::size_t>(n));
    if (chunk.find("\"class\":\"FRAME\"") != std::string_view::npos) {
      if (!first_frame) first_frame = now;
      last_frame = now;
    }
    out.append(chunk);
  }
  rusage usage{};
  p.status = gyrod.wait(&usage);
  p.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  p.cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
            1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  if (first_frame) {
    p.steady_s = std::chrono::duration<double>(last_frame - *first_frame).count();
    p.startup_s = std::chrono::duration<double>(*first_frame - t0).count();
    p.teardown_s = p.wall_s - std::chrono::duration<double>(last_frame - t0).count();
  }
  for (std::size_t at = 0; (at = out.find("\"class\":\"FRAME\"", at)) != std::string::npos; ++at) ++p.frames;
  p.summary = out.find("\"class\":\"SUMMARY\"") != std::string::npos;
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const long long count = argc > 1 ? std::atoll(argv[1]) : 3000;
  if (count < 500) {
    std::fprintf(stderr, "usage: bench_daemon_replay_max [frames >= 500, default 3000]\n");
    return 2;
  }
  ScratchDir dir("replay-max");
  const auto params = bench_simulation(count);
  const auto recording = dir.path() / "gyro.gyrodrec";
  const auto r0 = Clock::now();
  const std::int64_t frames = write_sim_recording(recording, params);
  std::printf("recording: %lld frames, 640x480 GREY, simulated gyro set at 25 fps (rendered in %.1f s)\n",
              static_cast<long long>(frames), std::chrono::duration<double>(Clock::now() - r0).count());
  const auto config = write_config(dir.path(), params.scene);

  std::printf("%6s %8s %8s %10s %12s %12s %14s %10s %10s\n", "pass", "status", "frames", "wall s", "fps (wall)",
              "fps (steady)", "CPU ms/frame", "start s", "end s");
  double best = 0;
  bool ok = true;
  for (int pass = 1; pass <= 3; ++pass) {
    const Pass p = run_once(dir.path(), config, recording);
    const double fps_wall = static_cast<double>(p.frames) / p.wall_s;
    const double fps_steady = p.steady_s > 0 ? static_cast<double>(p.frames - 1) / p.steady_s : 0.0;
    std::printf("%6d %8d %8lld %10.2f %12.0f %12.0f %14.3f %10.3f %10.3f\n", pass, p.status, p.frames, p.wall_s,
                fps_wall, fps_steady, 1e3 * p.cpu_s / static_cast<double>(std::max(1LL, p.frames)), p.startup_s,
                p.teardown_s);
    ok = ok && p.status == 0 && p.frames == frames && p.summary;
    if (pass > 1) best = std::max(best, fps_wall);
  }
  if (!ok) std::printf("WARNING: a pass did not deliver every frame and a SUMMARY with exit 0\n");
  std::printf("replay max, end to end (spawn to exit, passes 2-3 best): %.0f fps; target (issue 7) >= 1500 fps: %s\n",
              best, best >= 1500 ? "met" : "MISSED");
  return ok ? 0 : 1;
}
