#include "codec/jpeg_codec.hpp"

#include <string>

#include "codec/exif_orientation.hpp"
#include "core/error.hpp"

namespace gyrod::codec {

void JpegCodec::decode_grey(std::span<const std::uint8_t> jpeg, cv::Mat& grey, const ImageLimits& limits) {
  if (!decompressor_) decompressor_ = make_jpeg_decompressor();
  const auto size = static_cast<unsigned long>(jpeg.size());
  int width = 0;
  int height = 0;
  int subsampling = 0;
  int colorspace = 0;
  if (tjDecompressHeader3(decompressor_.get(), jpeg.data(), size, &width, &height, &subsampling, &colorspace) != 0) {
    throw InputError(std::string("not a readable JPEG (") + tjGetErrorStr2(decompressor_.get()) + ")");
  }
  if (colorspace == TJCS_CMYK || colorspace == TJCS_YCCK) {
    throw InputError("a CMYK JPEG (a print file, not a camera frame): save it as greyscale or RGB");
  }
  if (width <= 0 || height <= 0) throw InputError("a JPEG without pixels");
  const int orientation = exif_orientation(jpeg);
  const bool sideways = orientation >= 5 && orientation <= 8;  // turned upright, width and height swap
  check_image_size(static_cast<std::uint32_t>(sideways ? height : width),
                   static_cast<std::uint32_t>(sideways ? width : height), limits);
  grey.create(height, width, CV_8UC1);
  // A warning (a truncated or damaged file) is a failure: a frame half grey would be read as data.
  if (tjDecompress2(decompressor_.get(), jpeg.data(), size, grey.data, width, static_cast<int>(grey.step[0]), height,
                    TJPF_GRAY, TJFLAG_STOPONWARNING) != 0) {
    throw InputError(std::string("a damaged JPEG (") + tjGetErrorStr2(decompressor_.get()) + ")");
  }
  apply_exif_orientation(orientation, grey);
}

std::span<const std::uint8_t> JpegCodec::encode_grey(const cv::Mat& grey, int quality) {
  if (quality < 1 || quality > 100) throw InputError("JPEG quality must be 1..100, not " + std::to_string(quality));
  if (grey.empty() || grey.type() != CV_8UC1) throw InputError("the JPEG encoder takes 8-bit grey images (CV_8UC1)");
  if (!compressor_) compressor_ = make_jpeg_compressor();
  const unsigned long capacity = tjBufSize(grey.cols, grey.rows, TJSAMP_GRAY);
  if (encoded_.size() < capacity) encoded_.resize(capacity);
  unsigned char* out = encoded_.data();
  unsigned long size = capacity;
  // TurboJPEG compresses with the fast integer DCT unless told otherwise; the accurate
  // one is what libjpeg (and so OpenCV's imwrite, and gyrosim before codec/) uses.
  if (tjCompress2(compressor_.get(), grey.data, grey.cols, static_cast<int>(grey.step[0]), grey.rows, TJPF_GRAY, &out,
                  &size, TJSAMP_GRAY, quality, TJFLAG_NOREALLOC | TJFLAG_ACCURATEDCT) != 0) {
    throw SystemError(std::string("libjpeg-turbo: cannot encode a frame: ") + tjGetErrorStr2(compressor_.get()), 0);
  }
  return {encoded_.data(), size};
}

}  // namespace gyrod::codec
