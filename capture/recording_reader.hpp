#pragma once
// Reads a native recording (capture/recording_format.hpp) frame by frame. A file cut
// short or damaged by a power loss reads up to its last complete, intact frame, and
// says where and why it stopped.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "capture/recording_format.hpp"

namespace gyrod::capture::recording {

enum class End { not_yet, clean, truncated, damaged };

class Reader {
 public:
  /// Throws InputError if `path` is not a gyrod recording, has an unknown version or a
  /// damaged file header.
  explicit Reader(const std::filesystem::path& path);

  /// True if the file starts with the recording magic (cheap sniffing for replay:PATH).
  [[nodiscard]] static bool is_recording(const std::filesystem::path& path);

  [[nodiscard]] const nlohmann::json& metadata() const { return metadata_; }

  /// The next complete frame; false at the end of the file or at the first incomplete
  /// or damaged record (end() then says which).
  bool next(FrameRecord& record, std::vector<std::uint8_t>& payload);

  [[nodiscard]] End end() const { return end_; }
  [[nodiscard]] const std::string& end_reason() const { return end_reason_; }
  [[nodiscard]] std::int64_t frames_read() const { return frames_; }

 private:
  void stop(End end, std::string reason);

  std::filesystem::path path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_{nullptr, &std::fclose};
  nlohmann::json metadata_;
  std::uint64_t offset_ = 0;
  std::int64_t frames_ = 0;
  End end_ = End::not_yet;
  std::string end_reason_;
};

}  // namespace gyrod::capture::recording
