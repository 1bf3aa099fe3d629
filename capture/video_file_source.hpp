#pragma once
// A fake device's frames from any video file OpenCV's videoio reads, as GREY; frame i
// is stamped i / fps (container timestamps differ between backends).

#include <filesystem>

#include <opencv2/core/mat.hpp>
#include <opencv2/videoio.hpp>

#include "capture/frame_source.hpp"

namespace gyrod::capture {

class VideoFileSource final : public FrameSource {
 public:
  /// Throws InputError if OpenCV cannot open the file or decode its first frame.
  explicit VideoFileSource(const std::filesystem::path& path);

  [[nodiscard]] FrameFormat format() const override { return format_; }
  [[nodiscard]] double nominal_fps() const override { return fps_; }
  bool next(SourceFrame& frame) override;
  [[nodiscard]] std::string describe() const override;

 private:
  std::filesystem::path path_;
  cv::VideoCapture video_;
  FrameFormat format_;
  double fps_ = 25.0;
  std::int64_t index_ = 0;
  cv::Mat image_;
  cv::Mat grey_;
  bool have_first_ = false;
};

}  // namespace gyrod::capture
