#include "bench/daemon/daemon_bench_support.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sched.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include "capture/mjpeg_encoder.hpp"
#include "capture/recording_writer.hpp"
#include "sim/measurement_simulator.hpp"

namespace gyrod::daemon::bench {

namespace fs = std::filesystem;

ScratchDir::ScratchDir(const std::string& tag) {
  std::random_device rd;
  path_ = fs::temp_directory_path() /
          ("gyrod-bench-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(rd() % 1000000));
  fs::create_directories(path_);
  fs::permissions(path_, fs::perms::owner_all);
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

sim::SimulationParams bench_simulation(std::int64_t frames, double fps) {
  sim::SimulationParams params;
  sim::apply_signal_preset(params, "gyro");
  sim::apply_scene_preset(params.scene, "clean");
  params.timing.fps = fps;
  params.timing.duration_s = static_cast<double>(frames) / fps;
  params.timing.jitter_s = 0.0;
  params.timing.drop_probability = 0.0;
  params.seed = 7;
  return params;
}

std::int64_t write_sim_recording(const fs::path& path, const sim::SimulationParams& params,
                                 std::optional<int> mjpeg_quality) {
  sim::MeasurementSimulator simulator(params);
  capture::recording::Writer writer(
      path, {{"bench", mjpeg_quality ? "simulated gyro measurement, MJPEG" : "simulated gyro measurement"}}, 0.0);
  std::optional<capture::MjpegEncoder> encoder;
  if (mjpeg_quality) encoder.emplace(*mjpeg_quality, false);
  cv::Mat image;
  capture::RawBuffer raw;
  raw.flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_SOE;
  while (const auto frame = simulator.next()) {
    simulator.render(*frame, image);
    if (!image.isContinuous()) image = image.clone();
    raw.format = capture::packed_format(encoder ? capture::PixelFormat::mjpeg : capture::PixelFormat::grey,
                                        static_cast<std::uint32_t>(image.cols), static_cast<std::uint32_t>(image.rows));
    raw.bytes = encoder ? encoder->encode(image.data, image.cols, static_cast<int>(image.step[0]), image.rows)
                        : std::span<const std::uint8_t>(image.data, image.total());
    raw.sequence = frame->sequence;
    raw.device_sequence = static_cast<std::uint32_t>(frame->sequence);
    raw.timestamp_us = std::llround(frame->t_s * 1e6);
    raw.driver_timestamp_sec = raw.timestamp_us / 1000000;
    raw.driver_timestamp_usec = raw.timestamp_us % 1000000;
    writer.append(raw);
  }
  return writer.frames_written();
}

fs::path write_config(const fs::path& dir, const sim::SceneParams& scene, const std::string& extra) {
  const fs::path path = dir / "gyrod.toml";
  std::ofstream out(path);
  out << "[scale]\nzero_px = " << scene.scale.zero_px << "\npx_per_incr = " << scene.scale.px_per_incr
      << "\nsign = " << scene.scale.sign << "\n[pointer]\nrows = [" << scene.pointer_top_px << ", "
      << scene.pointer_bottom_px << "]\n[socket]\npath = \"" << (dir / "gyrod.sock").string()
      << "\"\n[journal]\ndirectory = \"" << (dir / "state").string() << "\"\n"
      << extra;
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return path;
}

std::string gyrod_binary() {
  return GYROD_BIN;
}

GyrodProcess::GyrodProcess(const std::vector<std::string>& args, const std::string& stdout_path,
                           const std::string& stderr_path, std::optional<int> cpu) {
  // Everything the child needs is prepared before fork(): after it, only
  // async-signal-safe calls (the bench has threads).
  std::vector<std::string> text{gyrod_binary()};
  text.insert(text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : text) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipe_fds[2] = {-1, -1};
  if (stdout_path.empty() && ::pipe2(pipe_fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
  cpu_set_t set;
  CPU_ZERO(&set);
  if (cpu) CPU_SET(*cpu, &set);
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid_ == 0) {
    if (cpu && ::sched_setaffinity(0, sizeof set, &set) != 0) ::_exit(126);
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = stdout_path.empty() ? pipe_fds[1] : ::open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0) ::_exit(126);
    ::dup2(in, STDIN_FILENO);
    ::dup2(out, STDOUT_FILENO);
    ::dup2(err, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  if (stdout_path.empty()) {
    ::close(pipe_fds[1]);
    stdout_ = gyrod::capture::UniqueFd(pipe_fds[0]);
  }
}

GyrodProcess::~GyrodProcess() {
  if (!reaped_) {
    ::kill(pid_, SIGKILL);
    (void)wait();
  }
}

void GyrodProcess::signal(int sig) const {
  ::kill(pid_, sig);
}

int GyrodProcess::wait(rusage* usage) {
  int raw = 0;
  rusage ignored{};
  while (::wait4(pid_, &raw, 0, usage != nullptr ? usage : &ignored) < 0 && errno == EINTR) {
  }
  reaped_ = true;
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
}

double process_cpu_s(pid_t pid) {
  return stat_cpu_s("/proc/" + std::to_string(pid) + "/stat");
}

double thread_cpu_s(pid_t pid, pid_t tid) {
  return stat_cpu_s("/proc/" + std::to_string(pid) + "/task/" + std::to_string(tid) + "/stat");
}

double stat_cpu_s(const std::string& path) {
  // read(2), not iostreams: /proc files are small, and GCC 12 warns inside istreambuf_iterator.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nan("");
  char text[1024];
  const ssize_t n = ::read(fd, text, sizeof text - 1);
  ::close(fd);
  if (n <= 0) return std::nan("");
  text[n] = '\0';
  // Fields after the command name (which may hold spaces) start after the last ')'.
  const char* p = std::strrchr(text, ')');
  if (p == nullptr) return std::nan("");
  ++p;
  unsigned long long ticks = 0;
  for (int field = 3; field <= 15 && *p != '\0'; ++field) {  // 3: state, 14: utime, 15: stime
    while (*p == ' ') ++p;
    char* end = nullptr;
    const unsigned long long value = std::strtoull(p, &end, 10);
    if (field >= 14) ticks += value;
    while (*p != ' ' && *p != '\0') ++p;
  }
  return static_cast<double>(ticks) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

std::optional<ProcMemory> process_memory(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  if (!in) return std::nullopt;
  ProcMemory m;
  bool any = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmRSS:", 0) == 0) {
      m.rss_kib = std::stol(line.substr(6));
      any = true;
    } else if (line.rfind("VmHWM:", 0) == 0) {
      m.hwm_kib = std::stol(line.substr(6));
    } else if (line.rfind("RssAnon:", 0) == 0) {
      m.anon_kib = std::stol(line.substr(8));
    } else if (line.rfind("RssFile:", 0) == 0) {
      m.file_kib = std::stol(line.substr(8));
    }
  }
  if (!any) return std::nullopt;
  return m;
}

gyrod::capture::UniqueFd connect_and_watch(const std::string& socket_path, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, socket_path.c_str(), sizeof address.sun_path - 1);
  for (;;) {
    gyrod::capture::UniqueFd fd(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0));
    if (::connect(fd.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0) {
      const char watch[] = "{\"class\":\"WATCH\"}\n";
      if (::send(fd.get(), watch, sizeof watch - 1, MSG_NOSIGNAL) != static_cast<ssize_t>(sizeof watch - 1)) {
        throw std::runtime_error("cannot send WATCH to " + socket_path);
      }
      return fd;
    }
    if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("no gyrod socket at " + socket_path);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

long long StreamCounter::feed(std::string_view chunk) {
  window_.append(chunk);
  long long n = 0;
  for (std::size_t at = 0; (at = window_.find(needle_, at)) != std::string::npos; at += needle_.size()) ++n;
  const std::size_t keep = std::min(window_.size(), needle_.size() - 1);
  window_.erase(0, window_.size() - keep);
  return n;
}

double quantile(std::vector<double>& samples, double q) {
  if (samples.empty()) return 0.0;
  std::sort(samples.begin(), samples.end());
  const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(q * static_cast<double>(samples.size()))));
  return samples[std::min(rank, samples.size()) - 1];
}

std::optional<long long> integer_field(std::string_view line, std::string_view key) {
  // "key": without building a string (no allocation per line).
  std::size_t at = 0;
  for (;; ++at) {
    at = line.find(key, at);
    if (at == std::string_view::npos) return std::nullopt;
    if (at > 0 && line[at - 1] == '"' && line.substr(at + key.size(), 2) == "\":") break;
  }
  long long value = 0;
  const char* begin = line.data() + at + key.size() + 2;
  const auto [end, ec] = std::from_chars(begin, line.data() + line.size(), value);
  if (ec != std::errc()) return std::nullopt;
  return value;
}

}  // namespace gyrod::daemon::bench
