#pragma once
// Shared by the end-to-end daemon benchmarks (the daemon's targets): simulated
// measurements written as native recordings, configs for them, the shipped gyrod as a
// child process with its CPU time and memory read from /proc, and a raw socket client.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <sys/resource.h>
#include <sys/types.h>

#include "capture/unique_fd.hpp"
#include "sim/scene_params.hpp"

namespace gyrod::daemon::bench {

/// A private directory under $TMPDIR, removed with its contents.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// The simulated measurement the benches replay: the gyro preset (Table 2), clean
/// scene, 640x480, `fps`, `frames` frames, no jitter and no lost frames.
[[nodiscard]] sim::SimulationParams bench_simulation(std::int64_t frames, double fps = 25.0);

/// Renders `params` into a native recording (capture/recording_writer.hpp), as a camera
/// session recorded by gyrod would be: GREY, or MJPEG at `mjpeg_quality` (what a UVC
/// camera sends). Returns the frames written.
std::int64_t write_sim_recording(const std::filesystem::path& path, const sim::SimulationParams& params,
                                 std::optional<int> mjpeg_quality = std::nullopt);

/// A gyrod config for `scene` ([scale], [pointer]) with the socket and the journal in
/// `dir`, plus `extra` TOML. Returns its path (dir/gyrod.toml).
std::filesystem::path write_config(const std::filesystem::path& dir, const sim::SceneParams& scene,
                                   const std::string& extra = "");

/// The shipped gyrod (GYROD_BIN) as a child process: stdout to `stdout_path` (empty:
/// a pipe, read with stdout_fd()), stderr to `stderr_path`, pinned to `cpu` if given.
class GyrodProcess {
 public:
  GyrodProcess(const std::vector<std::string>& args, const std::string& stdout_path, const std::string& stderr_path,
               std::optional<int> cpu);
  ~GyrodProcess();  ///< SIGKILLs a child still running
  GyrodProcess(const GyrodProcess&) = delete;
  GyrodProcess& operator=(const GyrodProcess&) = delete;

  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] int stdout_fd() const { return stdout_.get(); }
  void signal(int sig) const;
  /// Waits for the exit; the status (128 + signal if killed) and the child's rusage.
  int wait(rusage* usage = nullptr);

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  gyrod::capture::UniqueFd stdout_;
};

/// Path of the shipped gyrod.
[[nodiscard]] std::string gyrod_binary();

/// utime + stime of a process (all its threads) from /proc/PID/stat, s.
[[nodiscard]] double process_cpu_s(pid_t pid);
/// utime + stime of one thread, from /proc/PID/task/TID/stat, s.
[[nodiscard]] double thread_cpu_s(pid_t pid, pid_t tid);
/// utime + stime from a /proc stat file, s; NaN if unreadable.
[[nodiscard]] double stat_cpu_s(const std::string& path);

struct ProcMemory {
  long rss_kib = 0;   ///< VmRSS
  long hwm_kib = 0;   ///< VmHWM: peak resident set
  long anon_kib = 0;  ///< RssAnon: the process's own memory (heap, stacks, buffers)
  long file_kib = 0;  ///< RssFile: mapped files, nearly all shared-library pages
};
[[nodiscard]] std::optional<ProcMemory> process_memory(pid_t pid);

/// Connects to gyrod's socket (retrying until `timeout`) and sends WATCH.
[[nodiscard]] gyrod::capture::UniqueFd connect_and_watch(const std::string& socket_path,
                                                         std::chrono::milliseconds timeout);

/// Counts `needle` in a byte stream read in chunks, also where a chunk boundary splits it.
class StreamCounter {
 public:
  explicit StreamCounter(std::string needle) : needle_(std::move(needle)) {}
  /// Occurrences that end in `chunk`.
  long long feed(std::string_view chunk);

 private:
  std::string needle_;
  std::string window_;  // the previous chunk's last needle.size() - 1 bytes, then this chunk
};

/// The `q` quantile of `samples` (sorted in place); 0 if empty.
double quantile(std::vector<double>& samples, double q);

/// The number after `"key":` in an NDJSON line, if there is one.
[[nodiscard]] std::optional<long long> integer_field(std::string_view line, std::string_view key);

}  // namespace gyrod::daemon::bench
