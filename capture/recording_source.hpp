#pragma once
// A fake device's frames from a native recording: the recorded buffers unchanged, with
// the pipeline's recorded sequence numbers and timestamps, so a replay reproduces the
// live result bit for bit.

#include <filesystem>

#include "capture/frame_source.hpp"
#include "capture/log.hpp"
#include "capture/recording_reader.hpp"

namespace gyrod::capture {

class RecordingSource final : public FrameSource {
 public:
  /// Throws InputError if the file is not a readable recording or holds no frame.
  explicit RecordingSource(const std::filesystem::path& path, LogSink log = {});

  [[nodiscard]] FrameFormat format() const override { return format_; }
  [[nodiscard]] double nominal_fps() const override { return fps_; }
  bool next(SourceFrame& frame) override;
  [[nodiscard]] std::string describe() const override;

  [[nodiscard]] const nlohmann::json& metadata() const { return reader_.metadata(); }

 private:
  std::filesystem::path path_;
  recording::Reader reader_;
  LogSink log_;
  FrameFormat format_;
  double fps_ = 25.0;
  recording::FrameRecord pending_;
  std::vector<std::uint8_t> pending_payload_;
  bool have_pending_ = false;
};

}  // namespace gyrod::capture
