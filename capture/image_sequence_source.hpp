#pragma once
// A fake device's frames from an image-sequence directory (frames.csv + PNG/JPEG/PGM),
// delivered as GREY with the times of frames.csv.

#include <filesystem>

#include <opencv2/core/mat.hpp>

#include "capture/frame_source.hpp"
#include "capture/image_sequence_reader.hpp"
#include "capture/log.hpp"

namespace gyrod::capture {

class ImageSequenceSource final : public FrameSource {
 public:
  /// Throws InputError if frames.csv is malformed or its first frame cannot be read.
  explicit ImageSequenceSource(const std::filesystem::path& directory, LogSink log = {});

  [[nodiscard]] FrameFormat format() const override { return format_; }
  [[nodiscard]] double nominal_fps() const override { return fps_; }
  bool next(SourceFrame& frame) override;
  [[nodiscard]] std::string describe() const override;

  [[nodiscard]] const image_sequence::Reader& reader() const { return reader_; }

 private:
  image_sequence::Reader reader_;
  LogSink log_;
  FrameFormat format_;
  double fps_ = 25.0;
  std::size_t next_ = 0;
  cv::Mat image_;
};

}  // namespace gyrod::capture
