// bench_daemon_record: what RECORD costs and where frames go missing.
//
// Part 1, the recorder alone (daemon/frame_recorder.hpp, in-process, driven as the
// processing loop drives it): 640x480 GREY frames (300 kB) tapped at a real 25 fps, at
// the simulator's 20x pacing (500 fps) and back to back (max); per run the frames
// recorded and dropped (ring full), what a tap costs the processing thread, the writer
// thread's CPU and its throughput into the file (page cache, then fdatasync at most once
// a second and at the end).
//
// Part 2, the shipped gyrod on its simulator at 20x (as `gyroctl record` was used when
// the drops were seen): RECORDs of 25 and 250 frames, and for comparison windows of the
// same length without a recording. Per window the frames the source lost (STATUS
// `frames_lost`: capture queue drops, "processing fell behind") and the RECORDING's
// `dropped` (the recorder's ring was full), with the machine's load.
//   bench_daemon_record [max_frames]   (frames of the back-to-back run, default 600)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include "bench/daemon/daemon_bench_support.hpp"
#include "capture/pixel_format.hpp"
#include "daemon/frame_recorder.hpp"

namespace {

using namespace gyrod::daemon;
using namespace gyrod::daemon::bench;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;
using json = nlohmann::json;

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  std::string five;
  in >> one >> five;
  return one + " " + five;
}

// CPU time of every thread of this process but the main one, s.
double other_threads_cpu_s() {
  const pid_t pid = ::getpid();
  double sum = 0.0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc/self/task", ec)) {
    const int tid = std::atoi(entry.path().filename().c_str());
    if (tid != pid) sum += thread_cpu_s(pid, tid);
  }
  return sum;
}

struct RecorderRun {
  std::int64_t tapped = 0;
  RecorderEvent ended;
  double wall_s = 0.0;   ///< first tap to recording_ended
  double drain_s = 0.0;  ///< last tap to recording_ended (the writer catching up, the final sync)
  double writer_cpu_s = 0.0;
  double start_ms = 0.0;  ///< start_recording to recording_started (file created, ring prefaulted)
  std::vector<double> tap_us;
};

// One recording of `frames` frames tapped at `fps` (0: back to back).
RecorderRun run_recorder(const fs::path& state, const std::string& name, std::int64_t frames, double fps) {
  RecorderSettings settings;
  settings.state_directory = state.string();
  settings.min_free_bytes = 0;
  FrameRecorder recorder(settings);
  const auto format = gyrod::capture::packed_format(gyrod::capture::PixelFormat::grey, 640, 480);
  std::vector<std::vector<std::uint8_t>> images(8, std::vector<std::uint8_t>(640 * 480));
  std::uint64_t x = 88172645463325252ULL;
  for (auto& image : images) {
    for (auto& b : image) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      b = static_cast<std::uint8_t>(x);
    }
  }
  RecorderRun run;
  RecorderEvent e;
  std::optional<RecorderEvent> ended;
  const auto service = [&] {
    while (recorder.next_event(e)) {
      if (e.kind == RecorderEvent::Kind::recording_ended || e.kind == RecorderEvent::Kind::recording_refused) ended = e;
    }
  };
  std::string why;
  const auto asked = Clock::now();
  if (!recorder.start_recording(name, {}, 1, "", why)) throw std::runtime_error(why);
  while (recorder.recording_path().empty() && !ended) {
    service();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  run.start_ms = std::chrono::duration<double, std::milli>(Clock::now() - asked).count();
  if (ended) throw std::runtime_error("recording refused: " + ended->message);
  run.tap_us.reserve(static_cast<std::size_t>(frames));
  const double cpu0 = other_threads_cpu_s();
  const auto t0 = Clock::now();
  gyrod::capture::RawBuffer raw;
  raw.format = format;
  for (std::int64_t i = 0; i < frames; ++i) {
    if (fps > 0)
      std::this_thread::sleep_until(t0 + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(static_cast<double>(i) / fps)));
    raw.bytes = images[static_cast<std::size_t>(i) % images.size()];
    raw.sequence = i;
    raw.device_sequence = static_cast<std::uint32_t>(i);
    raw.timestamp_us = i * 40'000;
    const auto a = Clock::now();
    recorder.on_frame(raw);
    run.tap_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
    ++run.tapped;
    service();
  }
  const auto last_tap = Clock::now();
  recorder.stop_recording(RecordingEnd::stopped);
  while (!ended) {
    service();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const auto t1 = Clock::now();
  run.writer_cpu_s = other_threads_cpu_s() - cpu0;
  run.ended = *ended;
  run.wall_s = std::chrono::duration<double>(t1 - t0).count();
  run.drain_s = std::chrono::duration<double>(t1 - last_tap).count();
  std::error_code ignored;
  fs::remove(run.ended.path, ignored);  // hundreds of MB: do not keep them
  return run;
}

// Frames whose copy lands in ring pages not touched before (the ring's first pass,
// ring_bytes / entry): the cost of a cold page is the kernel's fault and zero-fill.
constexpr std::size_t kFirstPassFrames = (std::size_t{32} << 20) / (640 * 480 + 96);

void print_recorder_run(const char* label, const RecorderRun& r) {
  const std::size_t split = std::min(kFirstPassFrames, r.tap_us.size());
  std::vector<double> first(r.tap_us.begin(), r.tap_us.begin() + static_cast<std::ptrdiff_t>(split));
  std::vector<double> later(r.tap_us.begin() + static_cast<std::ptrdiff_t>(split), r.tap_us.end());
  std::vector<double> all = r.tap_us;
  const double mb = static_cast<double>(r.ended.bytes) / 1e6;
  std::printf("%-20s %6lld %8lld %7lld %8.1f %8.1f %8.1f %8.1f %7.1f %6.2f %7.1f %6.1f %6.1f\n", label,
              static_cast<long long>(r.tapped), static_cast<long long>(r.ended.frames),
              static_cast<long long>(r.ended.dropped), quantile(first, 0.5), quantile(later, 0.5), quantile(all, 0.99),
              quantile(all, 1.0), mb, r.wall_s, mb / r.wall_s, 100.0 * r.writer_cpu_s / r.wall_s, r.start_ms);
}

// A line-oriented client of gyrod's socket.
class Client {
 public:
  explicit Client(gyrod::capture::UniqueFd fd) : fd_(std::move(fd)) {}
  void send(json request) {
    const std::string line = request.dump() + "\n";
    if (::send(fd_.get(), line.data(), line.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(line.size())) {
      throw std::runtime_error("cannot send to gyrod");
    }
  }
  /// The next record for which `want` is true; others are skipped. Throws after `timeout`.
  template <class Want>
  json wait(Want want, std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      for (std::size_t nl; (nl = buffer_.find('\n')) != std::string::npos;) {
        json record = json::parse(buffer_.substr(0, nl), nullptr, false);
        buffer_.erase(0, nl + 1);
        if (!record.is_discarded() && want(record)) return record;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0) throw std::runtime_error("gyrod did not answer in time");
      pollfd p{fd_.get(), POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
      char chunk[1 << 16];
      const ssize_t n = ::recv(fd_.get(), chunk, sizeof chunk, 0);
      if (n <= 0) throw std::runtime_error("gyrod closed the connection");
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }
  json status() {
    send({{"class", "STATUS"}, {"tag", "s"}});
    return wait([](const json& r) { return r.value("class", "") == "STATUS"; }, std::chrono::seconds(10));
  }

 private:
  gyrod::capture::UniqueFd fd_;
  std::string buffer_;
};

struct Window {
  long long frames = 0;
  long long lost = 0;
  long long recorded = 0;
  long long record_dropped = 0;
  double wall_s = 0.0;
};

void print_window(const std::string& label, int n, const Window& w) {
  std::printf(
      "%-34s %3d %8lld %8lld %8.2f %9lld %8lld %7.2f\n", label.c_str(), n, w.frames, w.lost,
      w.frames + w.lost > 0 ? 100.0 * static_cast<double>(w.lost) / static_cast<double>(w.frames + w.lost) : 0.0,
      w.recorded, w.record_dropped, w.wall_s);
}

int gyrod_part() {
  ScratchDir dir("record");
  const auto scene = bench_simulation(1).scene;
  const auto config =
      write_config(dir.path(), scene, "[source]\nuri = \"sim\"\n[sim]\nspeed = 20\nduration_s = 3600.0\n");
  GyrodProcess gyrod({"--config", config.string()}, (dir.path() / "gyrod.stdout").string(),
                     (dir.path() / "gyrod.stderr").string(), std::nullopt);
  Client client(connect_and_watch((dir.path() / "gyrod.sock").string(), std::chrono::seconds(20)));
  client.send({{"class", "WATCH"}, {"enable", false}});
  // Warm-up: the simulator streams, the pipeline has settled.
  const auto warm = Clock::now();
  while (client.status().value("frames", 0LL) < 500) {
    if (Clock::now() - warm > std::chrono::seconds(30)) throw std::runtime_error("gyrod's simulator does not stream");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const auto window = [&](std::optional<std::int64_t> record_frames, double idle_s, int index) {
    Window w;
    const json before = client.status();
    const auto t0 = Clock::now();
    if (record_frames) {
      // Appended, not "r" + std::to_string(...): GCC 12's -Wrestrict false positive.
      std::string tag = "r";
      tag += std::to_string(index);
      std::string file = "bench-";
      file += std::to_string(index);
      client.send({{"class", "RECORD"}, {"frames", *record_frames}, {"file", file}, {"tag", tag}});
      const json ended = client.wait(
          [&](const json& r) {
            if (r.value("class", "") == "ERROR" && r.value("tag", "") == tag)
              throw std::runtime_error("RECORD: " + r.value("message", ""));
            return r.value("class", "") == "RECORDING" && r.value("event", "") == "ended";
          },
          std::chrono::seconds(60));
      w.recorded = ended.value("frames", 0LL);
      w.record_dropped = ended.value("dropped", 0LL);
      std::error_code ignored;
      fs::remove(ended.value("path", ""), ignored);
    } else {
      std::this_thread::sleep_for(std::chrono::duration<double>(idle_s));
    }
    const json after = client.status();
    w.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    w.frames = after.value("frames", 0LL) - before.value("frames", 0LL);
    w.lost = after.value("frames_lost", 0LL) - before.value("frames_lost", 0LL);
    return w;
  };
  const auto add = [](Window& sum, const Window& w) {
    sum.frames += w.frames;
    sum.lost += w.lost;
    sum.recorded += w.recorded;
    sum.record_dropped += w.record_dropped;
    sum.wall_s += w.wall_s;
  };
  std::printf("\nPart 2: the shipped gyrod, sim source at 20x (500 fps offered), socket + journal, load %s\n",
              load_average().c_str());
  std::printf("%-34s %3s %8s %8s %8s %9s %8s %7s\n", "window", "n", "frames", "lost", "lost %", "recorded", "dropped",
              "wall s");
  int index = 0;
  struct Plan {
    std::string label;
    std::optional<std::int64_t> frames;
    double idle_s;
    int repeats;
  };
  const std::vector<Plan> plans = {{"no recording, 0.25 s windows", std::nullopt, 0.25, 8},
                                   {"RECORD frames=25", 25, 0.0, 8},
                                   {"no recording, 1 s windows", std::nullopt, 1.0, 3},
                                   {"RECORD frames=250", 250, 0.0, 3}};
  for (const Plan& plan : plans) {
    Window sum;
    for (int k = 0; k < plan.repeats; ++k) add(sum, window(plan.frames, plan.idle_s, ++index));
    print_window(plan.label, plan.repeats, sum);
  }
  const json last = client.status();
  std::printf("gyrod overall: %lld frames processed, %lld lost by the source, %lld not published; load %s\n",
              last.value("frames", 0LL), last.value("frames_lost", 0LL), last.value("dropped", 0LL),
              load_average().c_str());
  gyrod.signal(SIGTERM);
  const int status = gyrod.wait();
  std::printf("gyrod exit status %d\n", status);
  return status == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::int64_t max_frames = argc > 1 ? std::atoll(argv[1]) : 600;
  if (max_frames < 10) {
    std::fprintf(stderr, "usage: bench_daemon_record [max_frames >= 10, default 600]\n");
    return 2;
  }
  try {
    ScratchDir dir("recorder");
    std::printf("Part 1: the recorder alone, 640x480 GREY (307 kB) frames, default 32 MiB ring; load %s\n",
                load_average().c_str());
    std::printf("%-20s %6s %8s %7s %8s %8s %8s %8s %7s %6s %7s %6s %6s\n", "run", "tapped", "recorded", "dropped",
                "tap p50", "tap p50", "tap p99", "tap max", "MB", "wall", "MB/s", "writer", "start");
    std::printf("%-20s %6s %8s %7s %8s %8s %8s %8s %7s %6s %7s %6s %6s\n", "", "", "", "", "1st pass", "later", "us",
                "us", "", "s", "", "% core", "ms");
    print_recorder_run("25 fps, 10 s", run_recorder(dir.path(), "live", 250, 25.0));
    print_recorder_run("500 fps (20x), 25", run_recorder(dir.path(), "fast25", 25, 500.0));
    print_recorder_run("500 fps (20x), 1000", run_recorder(dir.path(), "fast1000", 1000, 500.0));
    print_recorder_run("max, back to back", run_recorder(dir.path(), "max", max_frames, 0.0));
    std::printf(
        "(tap: on_frame on the processing thread, us; 1st pass: frames %zu and before, whose copy lands in ring\n"
        " pages not touched since the ring was discarded. MB/s: the file's bytes over first tap to RECORDING\n"
        " ended, the final fdatasync included; writer: the recorder thread's CPU over the same wall time;\n"
        " start: start_recording to recording_started, the file created and the ring prefaulted)\n",
        kFirstPassFrames);
    return gyrod_part();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_daemon_record: %s\n", e.what());
    return 1;
  }
}
