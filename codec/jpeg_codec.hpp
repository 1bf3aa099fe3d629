#pragma once
// JPEG files to and from 8-bit grey with libjpeg-turbo: decoding yields the luma
// (what OpenCV's imread(IMREAD_GRAYSCALE) yields), turned upright by the Exif
// orientation; encoding writes a greyscale JPEG. Buffers are kept between calls, so a
// sequence of same-sized frames allocates once.

#include <cstdint>
#include <span>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "codec/image_limits.hpp"
#include "codec/turbojpeg_handle.hpp"

namespace gyrod::codec {

class JpegCodec {
 public:
  /// Decodes a baseline or progressive JPEG into `grey` (CV_8UC1). Throws InputError
  /// with libjpeg-turbo's reason for a corrupt or truncated file, or a CMYK one, and
  /// before allocating anything for a size `limits` does not take (the upright size).
  void decode_grey(std::span<const std::uint8_t> jpeg, cv::Mat& grey, const ImageLimits& limits = {});

  /// Encodes `grey` (CV_8UC1) at `quality` 1..100; the bytes stay valid until the next
  /// call. Throws InputError for a bad quality or image, SystemError if libjpeg-turbo fails.
  std::span<const std::uint8_t> encode_grey(const cv::Mat& grey, int quality);

 private:
  TurboJpegHandle decompressor_;
  TurboJpegHandle compressor_;
  std::vector<std::uint8_t> encoded_;
};

}  // namespace gyrod::codec
