// gyrod-opencv-media.so: the MediaModule (capture/media_module.hpp) over OpenCV's
// videoio and imgcodecs. Built as a module, never linked into gyrod: see that header.
// Errors stay inside: OpenCV's exceptions become `why` strings at this boundary.

#include <cmath>
#include <memory>
#include <string>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "capture/media_module.hpp"

namespace gyrod::capture {

namespace {

void to_grey(const cv::Mat& image, cv::Mat& grey) {
  if (image.channels() == 1) {
    if (image.depth() == CV_8U) {
      grey = image;
    } else {
      image.convertTo(grey, CV_8U, image.depth() == CV_16U ? 255.0 / 65535.0 : 1.0);
    }
  } else {
    cv::cvtColor(image, grey, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  }
}

class OpenCvVideoReader final : public VideoReader {
 public:
  bool open(const std::string& path, std::string& why) {
    // OpenCV logs every backend it tries to stderr; a file that is no video is the
    // caller's error message, not a screenful of GStreamer's.
    const auto previous = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    try {
      // Only file backends: CAP_ANY would also probe camera SDKs (slowly, leaking in libusb).
      have_first_ = (video_.open(path, cv::CAP_FFMPEG) || video_.open(path, cv::CAP_OPENCV_MJPEG)) &&
                    video_.read(first_) && !first_.empty();
    } catch (const cv::Exception& e) {
      why = e.what();
      have_first_ = false;
    }
    cv::utils::logging::setLogLevel(previous);
    if (!have_first_ && why.empty()) why = "no OpenCV backend (ffmpeg, MJPEG) decodes it";
    return have_first_;
  }

  [[nodiscard]] double fps() const override {
    const double fps = video_.get(cv::CAP_PROP_FPS);
    return std::isfinite(fps) && fps > 0.0 ? fps : 0.0;
  }

  bool read_grey(cv::Mat& grey) override {
    try {
      if (have_first_) {
        have_first_ = false;
      } else if (!video_.read(first_) || first_.empty()) {
        return false;
      }
      to_grey(first_, grey);
      return true;
    } catch (const cv::Exception&) {
      return false;  // a frame OpenCV cannot decode ends the file, as a read error does in videoio
    }
  }

 private:
  cv::VideoCapture video_;
  cv::Mat first_;
  bool have_first_ = false;
};

class OpenCvMediaModule final : public MediaModule {
 public:
  std::unique_ptr<VideoReader> open_video(const std::string& path, std::string& why) override {
    auto reader = std::make_unique<OpenCvVideoReader>();
    if (!reader->open(path, why)) return nullptr;
    return reader;
  }

  bool read_grey_image(const std::string& path, cv::Mat& grey, std::string& why) override {
    try {
      const cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
      if (image.empty()) {
        why = "not an image OpenCV reads";
        return false;
      }
      to_grey(image, grey);
      return true;
    } catch (const cv::Exception& e) {
      why = e.what();
      return false;
    }
  }
};

}  // namespace

}  // namespace gyrod::capture

extern "C" {
int gyrod_media_module_abi() {
  return gyrod::capture::kMediaModuleAbi;
}
gyrod::capture::MediaModule* gyrod_media_module() {
  static gyrod::capture::OpenCvMediaModule module;
  return &module;
}
}
