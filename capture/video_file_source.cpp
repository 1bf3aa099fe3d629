#include "capture/video_file_source.hpp"

#include <cmath>
#include <cstring>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>

#include "capture/timestamp_source.hpp"
#include "core/error.hpp"

namespace gyrod::capture {

VideoFileSource::VideoFileSource(const std::filesystem::path& path) : path_(path) {
  // OpenCV logs every backend it tries to stderr; a file that is no video is our
  // InputError, not a screenful of GStreamer messages.
  const auto previous = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  // Only file backends: CAP_ANY would also probe camera SDKs (slowly, leaking in libusb).
  const bool opened = video_.open(path.string(), cv::CAP_FFMPEG) || video_.open(path.string(), cv::CAP_OPENCV_MJPEG);
  const bool first = opened && video_.read(image_) && !image_.empty();
  cv::utils::logging::setLogLevel(previous);
  if (!first) {
    throw InputError(path.string() +
                     " is not a video OpenCV can read (nor a gyrod recording or an image-sequence directory)");
  }
  have_first_ = true;
  const double fps = video_.get(cv::CAP_PROP_FPS);
  if (std::isfinite(fps) && fps > 0.1 && fps <= 1000.0) fps_ = fps;
  format_ = packed_format(PixelFormat::grey, static_cast<std::uint32_t>(image_.cols),
                          static_cast<std::uint32_t>(image_.rows));
}

bool VideoFileSource::next(SourceFrame& frame) {
  while (true) {
    if (!have_first_ && !video_.read(image_)) return false;
    have_first_ = false;
    if (image_.empty()) return false;
    const std::int64_t index = index_++;
    if (static_cast<std::uint32_t>(image_.cols) != format_.width_px ||
        static_cast<std::uint32_t>(image_.rows) != format_.height_px) {
      continue;  // a size change mid-file: not something a camera does; the frame is lost
    }
    if (image_.channels() == 1) {
      grey_ = image_;
    } else {
      cv::cvtColor(image_, grey_, image_.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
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
