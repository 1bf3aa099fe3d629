// bench_daemon_live_cpu: the targets "<= 2 % of one core at live 25 fps" (GREY) and
// "<= 1 % of one core at 25 fps MJPEG". The shipped gyrod as the service
// runs (socket, journal, one WATCH client reading every frame), pinned to one core,
// replaying a native 640x480 recording of a simulated gyro measurement with real-time
// pacing: 25 fps through the fake V4L2 device, the capture thread, the decode, the
// readout, the fitter, the journal and the socket. A recording, not the `sim` source:
// the simulator renders each frame (~1 ms), which a camera does not cost; for MJPEG the
// recording holds the JPEGs a UVC camera sends (q95, 4:2:2, no Huffman tables), so the
// encode is not in gyrod either. Cases: GREY; MJPEG with band decode (gyrod's default:
// only the readout's rows); MJPEG decoded whole (GYROD_MJPEG_DECODE=full), to compare.
// The figure is the process's CPU time (utime + stime of all threads, /proc/PID/stat)
// over a window that starts once frames flow plus a warm-up, per thread too.
//   bench_daemon_live_cpu [seconds] [grey|mjpeg|all]
//     window, default 20 (each recording is 10 s longer); cases, default all
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <linux/videodev2.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include "bench/daemon/daemon_bench_support.hpp"

namespace {

using namespace gyrod::daemon::bench;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

// CPU time per thread (tid -> s) from /proc/PID/task/*/stat.
std::map<int, double> threads_cpu_s(pid_t pid) {
  std::map<int, double> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
    const int tid = std::atoi(entry.path().filename().c_str());
    out[tid] = thread_cpu_s(pid, tid);
  }
  return out;
}

std::string thread_name(pid_t pid, int tid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/task/" + std::to_string(tid) + "/comm");
  std::string name;
  std::getline(in, name);
  return name;
}

enum class Case { grey, mjpeg_band, mjpeg_full };

struct Figure {
  double percent = 0.0;
  double fake_device_percent = 0.0;  ///< the fake V4L2 device's thread: the camera's stand-in, not gyrod's work
  double fps = 0.0;
  bool ok = false;
};

const char* describe(Case c) {
  switch (c) {
    case Case::grey:
      return "GREY";
    case Case::mjpeg_band:
      return "MJPEG q95, band decode (default)";
    case Case::mjpeg_full:
      return "MJPEG q95, full decode (GYROD_MJPEG_DECODE=full)";
  }
  return "?";
}

Figure run_case(Case which, double window_s) {
  constexpr double kWarmUp_s = 3.0;
  ScratchDir dir("live-cpu");
  const auto frames_total = static_cast<std::int64_t>((window_s + kWarmUp_s + 7.0) * 25.0);
  const auto params = bench_simulation(frames_total);
  const auto recording = dir.path() / "gyro.gyrodrec";
  write_sim_recording(recording, params, which == Case::grey ? std::nullopt : std::optional<int>(95));
  const auto config = write_config(dir.path(), params.scene,
                                   "[source]\nuri = \"replay:" + recording.string() + "\"\nspeed = \"realtime\"\n");
  const int cpu = static_cast<int>(std::thread::hardware_concurrency()) - 1;

  if (which == Case::mjpeg_full) ::setenv("GYROD_MJPEG_DECODE", "full", 1);  // no other thread runs now
  GyrodProcess gyrod({"--config", config.string()}, (dir.path() / "gyrod.stdout").string(),
                     (dir.path() / "gyrod.stderr").string(), cpu);
  ::unsetenv("GYROD_MJPEG_DECODE");
  auto client = connect_and_watch((dir.path() / "gyrod.sock").string(), std::chrono::seconds(20));
  std::atomic<long long> frames{0};
  std::atomic<bool> done{false};
  std::thread reader([&] {
    char buffer[1 << 16];
    pollfd p{client.get(), POLLIN, 0};
    while (!done.load()) {
      if (::poll(&p, 1, 100) <= 0) continue;
      const ssize_t n = ::recv(client.get(), buffer, sizeof buffer, 0);
      if (n <= 0) break;
      const std::string_view chunk(buffer, static_cast<std::size_t>(n));
      for (std::size_t at = 0; (at = chunk.find("\"class\":\"FRAME\"", at)) != std::string_view::npos; ++at) {
        frames.fetch_add(1);
      }
    }
  });
  const auto wait_start = Clock::now();
  while (frames.load() == 0 && Clock::now() - wait_start < std::chrono::seconds(30)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(kWarmUp_s));

  const auto t0 = Clock::now();
  const double cpu0 = process_cpu_s(gyrod.pid());
  const auto threads0 = threads_cpu_s(gyrod.pid());
  const long long frames0 = frames.load();
  std::this_thread::sleep_for(std::chrono::duration<double>(window_s));
  const double cpu1 = process_cpu_s(gyrod.pid());
  const auto threads1 = threads_cpu_s(gyrod.pid());
  const long long frames1 = frames.load();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  std::map<int, std::string> names;
  for (const auto& entry : threads1) names[entry.first] = thread_name(gyrod.pid(), entry.first);

  gyrod.signal(SIGTERM);
  const int status = gyrod.wait();
  done = true;
  reader.join();

  const double fps = static_cast<double>(frames1 - frames0) / wall;
  const double percent = 100.0 * (cpu1 - cpu0) / wall;
  std::printf("== %s\n", describe(which));
  std::printf("gyrod (service: socket, journal, 1 WATCH client), pinned to CPU %d, replay of a 640x480 %s\n", cpu,
              which == Case::grey ? "GREY" : "MJPEG");
  std::printf("recording at real-time pacing; window %.1f s after %.0f s of warm-up; exit status %d\n", wall, kWarmUp_s,
              status);
  std::printf("frames received by the client: %.2f fps\n", fps);
  std::printf("%8s %-16s %12s\n", "tid", "thread", "% of a core");
  double fake_device_percent = 0.0;
  for (const auto& [tid, s1] : threads1) {
    const auto before = threads0.find(tid);
    const double s0 = before != threads0.end() ? before->second : 0.0;
    std::printf("%8d %-16s %12.2f\n", tid, names[tid].c_str(), 100.0 * (s1 - s0) / wall);
    if (names[tid] == "gyrod-fake-v4l2") fake_device_percent += 100.0 * (s1 - s0) / wall;
  }
  const double target = which == Case::grey ? 2.0 : 1.0;
  std::printf("process CPU at live 25 fps: %.2f %% of one core (%.3f ms per frame); target (issue %s) <= %.0f %%: %s\n",
              percent, fps > 0 ? 1e3 * (cpu1 - cpu0) / (fps * wall) : 0.0, which == Case::grey ? "7" : "15", target,
              which == Case::mjpeg_full ? "(comparison only)" : (percent <= target ? "met" : "MISSED"));
  std::printf("(CPU time has the kernel's tick resolution, %ld Hz: +-%.2f %% over this window)\n",
              ::sysconf(_SC_CLK_TCK), 100.0 * 2.0 / static_cast<double>(::sysconf(_SC_CLK_TCK)) / wall);
  if (which == Case::mjpeg_full) {
    std::ifstream err(dir.path() / "gyrod.stderr");
    bool said = false;
    for (std::string line; std::getline(err, line);)
      said = said || line.find("GYROD_MJPEG_DECODE=full") != std::string::npos;
    if (!said) {
      std::printf("warning: gyrod did not say it decodes whole frames; this figure may be the band decode's\n");
    }
  }
  return Figure{percent, fake_device_percent, fps, fps > 20.0 && status == 0};
}

}  // namespace

int main(int argc, char** argv) {
  const double window_s = argc > 1 ? std::atof(argv[1]) : 20.0;
  const std::string cases = argc > 2 ? argv[2] : "all";
  if (window_s < 5.0 || (cases != "all" && cases != "grey" && cases != "mjpeg")) {
    std::fprintf(stderr, "usage: bench_daemon_live_cpu [window seconds >= 5, default 20] [grey|mjpeg|all]\n");
    return 2;
  }
  std::vector<Case> run;
  if (cases != "mjpeg") run.push_back(Case::grey);
  if (cases != "grey") {
    run.push_back(Case::mjpeg_band);
    run.push_back(Case::mjpeg_full);
  }
  bool ok = true;
  std::vector<std::pair<Case, Figure>> figures;
  for (const Case c : run) {
    const Figure f = run_case(c, window_s);
    figures.emplace_back(c, f);
    ok = ok && f.ok;
    std::printf("\n");
  }
  std::printf(
      "summary, process CPU at live 25 fps (%% of one core; without the fake device's thread, which stands\n"
      "in for the camera and its driver):\n");
  for (const auto& [c, f] : figures) {
    std::printf("  %-50s %6.2f %%  (%5.2f %% without the fake device; %.2f fps)\n", describe(c), f.percent,
                f.percent - f.fake_device_percent, f.fps);
  }
  return ok ? 0 : 1;
}
