#pragma once
// Image files as 8-bit grey frames: PNG, JPEG and PGM/PPM read and written by codec/
// (told apart by their first bytes, not their names); any other format OpenCV reads
// (BMP, TIFF, WebP, ...) through the OpenCV media module (capture/media_module.hpp).
// Buffers are kept between calls, so a sequence of same-sized frames allocates once.
// Nothing in a file decides how much memory is taken: only regular files of at most
// kMaxImageFileBytes are read, and an image's size is checked from its header against
// the caller's limits (codec/image_limits.hpp) before it is decoded.

#include <cstdint>
#include <filesystem>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "capture/image_sequence_format.hpp"
#include "codec/image_limits.hpp"
#include "codec/jpeg_codec.hpp"

namespace gyrod::capture {

/// The largest image file read (a 24-megapixel PNG of noise is ~40 MB).
inline constexpr std::size_t kMaxImageFileBytes = std::size_t{64} << 20;

class GreyImageFileReader {
 public:
  /// Reads `path` into `grey` (CV_8UC1). Throws InputError naming the file and what is
  /// wrong with it (missing, unreadable, not a regular file, too large, damaged, of a
  /// size `limits` does not take, a format nothing here reads).
  void read(const std::filesystem::path& path, cv::Mat& grey, const codec::ImageLimits& limits = {});

 private:
  std::vector<std::uint8_t> bytes_;
  cv::Mat scratch_;
  codec::JpegCodec jpeg_;
};

class GreyImageFileWriter {
 public:
  /// Writes `grey` (CV_8UC1) to `path` as `format` (JPEG at `jpeg_quality` 1..100),
  /// replacing a file of that name. Throws InputError for a bad image or quality,
  /// SystemError naming the path if the file cannot be written completely.
  void write(const std::filesystem::path& path, const cv::Mat& grey, image_sequence::ImageFormat format,
             int jpeg_quality = 95);

 private:
  std::vector<std::uint8_t> encoded_;
  codec::JpegCodec jpeg_;
};

}  // namespace gyrod::capture
