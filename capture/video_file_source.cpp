#include "capture/video_file_source.hpp"

#include <cmath>
#include <cstring>

#include "capture/timestamp_source.hpp"
#include "core/error.hpp"

namespace gyrod::capture {

VideoFileSource::VideoFileSource(const std::filesystem::path& path) : path_(path) {
  std::string why;
  video_ = media_module().open_video(path.string(), why);
  if (!video_ || !video_->read_grey(grey_) || grey_.empty()) {
    throw InputError(path.string() + " is not a video OpenCV can read (" + (why.empty() ? "no first frame" : why) +
                     "), nor a gyrod recording or an image-sequence directory");
  }
  have_first_ = true;
  const double fps = video_->fps();
  if (fps > 0.1 && fps <= 1000.0) fps_ = fps;
  format_ =
      packed_format(PixelFormat::grey, static_cast<std::uint32_t>(grey_.cols), static_cast<std::uint32_t>(grey_.rows));
}

bool VideoFileSource::next(SourceFrame& frame) {
  while (true) {
    if (!have_first_ && !video_->read_grey(grey_)) return false;
    have_first_ = false;
    if (grey_.empty()) return false;
    const std::int64_t index = index_++;
    if (static_cast<std::uint32_t>(grey_.cols) != format_.width_px ||
        static_cast<std::uint32_t>(grey_.rows) != format_.height_px) {
      continue;  // a size change mid-file: not something a camera does; the frame is lost
    }
    frame.bytes.resize(static_cast<std::size_t>(format_.width_px) * format_.height_px);
    for (int y = 0; y < grey_.rows; ++y) {
      std::memcpy(frame.bytes.data() + static_cast<std::size_t>(y) * format_.width_px, grey_.ptr(y), format_.width_px);
    }
    frame.sequence = index;
    frame.timestamp_us = std::llround(static_cast<double>(index) * 1e6 / fps_);
    frame.timestamp_flags = timestamp_flags(TimestampSource::unknown);  // nominal: index / fps
    return true;
  }
}

std::string VideoFileSource::describe() const {
  char fps[32];
  std::snprintf(fps, sizeof fps, "%.3g", fps_);
  return "video file " + path_.string() + " (" + std::to_string(format_.width_px) + "x" +
         std::to_string(format_.height_px) + ", " + fps + " fps)";
}

}  // namespace gyrod::capture
