#pragma once
// Image files as 8-bit grey frames: PNG, JPEG and PGM/PPM read and written by codec/
// (told apart by their first bytes, not their names); any other format OpenCV reads
// (BMP, TIFF, WebP, ...) through the OpenCV media module (capture/media_module.hpp).
// Buffers are kept between calls, so a sequence of same-sized frames allocates once.

#include <cstdint>
#include <filesystem>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "capture/image_sequence_format.hpp"
#include "codec/jpeg_codec.hpp"

namespace gyrod::capture {

class GreyImageFileReader {
 public:
  /// Reads `path` into `grey` (CV_8UC1). Throws InputError naming the file and what is
  /// wrong with it (missing, unreadable, damaged, a format nothing here reads).
  void read(const std::filesystem::path& path, cv::Mat& grey);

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
