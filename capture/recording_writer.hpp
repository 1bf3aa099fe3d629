#pragma once
// Writes a native recording (capture/recording_format.hpp) while streaming: one
// writev per frame straight from the driver's buffer (memory stays bounded by one
// frame header), fdatasync at most every sync interval. A power loss leaves a file
// that reads back up to its last complete frame.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "capture/pixel_format.hpp"
#include "capture/raw_buffer.hpp"
#include "capture/unique_fd.hpp"

namespace gyrod::capture::recording {

class Writer {
 public:
  /// Creates `path` (never overwrites: InputError if it exists) and writes the file
  /// header: `metadata` (camera, format, controls, config...) plus "created_utc" and
  /// "software". `sync_interval_s` <= 0 never syncs (the kernel writes back in its time).
  Writer(const std::filesystem::path& path, nlohmann::json metadata, double sync_interval_s = 1.0);
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer();

  /// Appends one frame. Throws SystemError if the write fails (disk full, I/O error) and
  /// InputError if the format differs from the first frame's (start a new recording).
  void append(const RawBuffer& frame);

  /// fdatasync now.
  void sync();

  [[nodiscard]] std::int64_t frames_written() const { return frames_; }
  [[nodiscard]] std::uint64_t bytes_written() const { return bytes_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  void write_all(const void* first, std::size_t first_bytes, const void* second, std::size_t second_bytes);

  std::filesystem::path path_;
  UniqueFd fd_;
  std::chrono::steady_clock::duration sync_interval_{};
  std::chrono::steady_clock::time_point last_sync_{};
  std::optional<FrameFormat> format_;
  std::int64_t frames_ = 0;
  std::uint64_t bytes_ = 0;
};

}  // namespace gyrod::capture::recording
