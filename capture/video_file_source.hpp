#pragma once
// A fake device's frames from any video file OpenCV's videoio reads (through the
// OpenCV media module, capture/media_module.hpp), as GREY; frame i is stamped i / fps
// (container timestamps differ between backends).

#include <filesystem>
#include <memory>

#include <opencv2/core/mat.hpp>

#include "capture/frame_source.hpp"
#include "capture/media_module.hpp"

namespace gyrod::capture {

class VideoFileSource final : public FrameSource {
 public:
  /// Throws InputError if OpenCV cannot open the file or decode its first frame, or if
  /// the media module is not installed.
  explicit VideoFileSource(const std::filesystem::path& path);

  [[nodiscard]] FrameFormat format() const override { return format_; }
  [[nodiscard]] double nominal_fps() const override { return fps_; }
  bool next(SourceFrame& frame) override;
  [[nodiscard]] std::string describe() const override;

 private:
  std::filesystem::path path_;
  std::unique_ptr<VideoReader> video_;
  FrameFormat format_;
  double fps_ = 25.0;
  std::int64_t index_ = 0;
  cv::Mat grey_;
  bool have_first_ = false;
};

}  // namespace gyrod::capture
