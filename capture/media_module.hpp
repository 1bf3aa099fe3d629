#pragma once
// What gyrod reads through OpenCV's imgcodecs and videoio: video files (`replay:clip.mp4`)
// and image files in formats codec/ does not read (BMP, TIFF, WebP, ...). These live in
// a module, gyrod-opencv-media.so, that is dlopen()ed on first use: linked into gyrod,
// the ~250 shared libraries they pull in on Debian (ffmpeg, GStreamer, GDAL, poppler,
// ...) would cost every live measurement ~50 MiB of resident memory; loaded on demand
// they cost only the replays that need them.
//
// The module is built by the same build as gyrod; kMediaModuleAbi is bumped whenever
// this interface changes, so a stale installed module is refused, not called.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace gyrod::capture {

inline constexpr int kMediaModuleAbi = 1;
inline constexpr const char* kMediaModuleFile = "gyrod-opencv-media.so";

/// Frames of one video file, in order.
class VideoReader {
 public:
  virtual ~VideoReader() = default;
  /// The container's frame rate, or 0 if it states none.
  [[nodiscard]] virtual double fps() const = 0;
  /// The next frame as 8-bit grey; false at the end of the file.
  virtual bool read_grey(cv::Mat& grey) = 0;
};

class MediaModule {
 public:
  virtual ~MediaModule() = default;
  /// Opens `path` and decodes its first frame; nullptr with `why` if OpenCV cannot.
  virtual std::unique_ptr<VideoReader> open_video(const std::string& path, std::string& why) = 0;
  /// Reads `path` as 8-bit grey; false with `why` if OpenCV cannot.
  virtual bool read_grey_image(const std::string& path, cv::Mat& grey, std::string& why) = 0;
};

/// The module, loaded on the first call (thread-safe) and kept until exit. Throws
/// InputError saying where it looked and what failed there.
[[nodiscard]] MediaModule& media_module();

/// Where media_module() looks, in order: $GYROD_MODULE_DIR; the build tree's module
/// directory when the running program lives in that build tree; the install directory.
[[nodiscard]] std::vector<std::filesystem::path> media_module_candidates();

}  // namespace gyrod::capture

// The module's entry points (C names, so dlsym finds them unmangled).
extern "C" {
int gyrod_media_module_abi();
gyrod::capture::MediaModule* gyrod_media_module();
}
