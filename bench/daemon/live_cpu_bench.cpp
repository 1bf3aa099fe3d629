// bench_daemon_live_cpu: issue 7's "<= 2 % of one core at live 25 fps". The shipped
// gyrod as the service runs (socket, journal, one WATCH client reading every frame),
// pinned to one core, replaying a native 640x480 GREY recording of a simulated gyro
// measurement with real-time pacing: 25 fps through the fake V4L2 device, the capture
// thread, the readout, the fitter, the journal and the socket. A recording, not the
// `sim` source: the simulator renders each frame (~1 ms), which a camera does not cost.
// The figure is the process's CPU time (utime + stime of all threads, /proc/PID/stat)
// over a window that starts once frames flow plus a warm-up, per thread too.
//   bench_daemon_live_cpu [seconds]   (window, default 20; the recording is 10 s longer)
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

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

}  // namespace

int main(int argc, char** argv) {
  const double window_s = argc > 1 ? std::atof(argv[1]) : 20.0;
  if (window_s < 5.0) {
    std::fprintf(stderr, "usage: bench_daemon_live_cpu [window seconds >= 5, default 20]\n");
    return 2;
  }
  constexpr double kWarmUp_s = 3.0;
  ScratchDir dir("live-cpu");
  const auto frames_total = static_cast<std::int64_t>((window_s + kWarmUp_s + 7.0) * 25.0);
  const auto params = bench_simulation(frames_total);
  const auto recording = dir.path() / "gyro.gyrodrec";
  write_sim_recording(recording, params);
  const auto config = write_config(dir.path(), params.scene,
                                   "[source]\nuri = \"replay:" + recording.string() + "\"\nspeed = \"realtime\"\n");
  const int cpu = static_cast<int>(std::thread::hardware_concurrency()) - 1;

  GyrodProcess gyrod({"--config", config.string()}, (dir.path() / "gyrod.stdout").string(),
                     (dir.path() / "gyrod.stderr").string(), cpu);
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
  std::printf("gyrod (service: socket, journal, 1 WATCH client), pinned to CPU %d, replay of a 640x480 GREY\n", cpu);
  std::printf("recording at real-time pacing; window %.1f s after %.0f s of warm-up; exit status %d\n", wall, kWarmUp_s,
              status);
  std::printf("frames received by the client: %.2f fps\n", fps);
  std::printf("%8s %-16s %12s\n", "tid", "thread", "% of a core");
  for (const auto& [tid, s1] : threads1) {
    const auto before = threads0.find(tid);
    const double s0 = before != threads0.end() ? before->second : 0.0;
    std::printf("%8d %-16s %12.2f\n", tid, names[tid].c_str(), 100.0 * (s1 - s0) / wall);
  }
  std::printf("process CPU at live 25 fps: %.2f %% of one core (%.3f ms per frame); target (issue 7) <= 2 %%: %s\n",
              percent, fps > 0 ? 1e3 * (cpu1 - cpu0) / (fps * wall) : 0.0, percent <= 2.0 ? "met" : "MISSED");
  std::printf("(CPU time has the kernel's tick resolution, %ld Hz: +-%.2f %% over this window)\n",
              ::sysconf(_SC_CLK_TCK), 100.0 * 2.0 / static_cast<double>(::sysconf(_SC_CLK_TCK)) / wall);
  return fps > 20.0 && status == 0 ? 0 : 1;
}
