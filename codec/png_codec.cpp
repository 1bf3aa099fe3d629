#include "codec/png_codec.hpp"

#include <string>

#include <opencv2/imgproc.hpp>
#include <png.h>

#include "core/error.hpp"

namespace gyrod::codec {

namespace {

// png_image owns libpng's state until finish_read or free; this frees it on every path.
struct PngImage {
  png_image image{};
  PngImage() { image.version = PNG_IMAGE_VERSION; }
  ~PngImage() { png_image_free(&image); }
  PngImage(const PngImage&) = delete;
  PngImage& operator=(const PngImage&) = delete;
};

}  // namespace

void decode_png_grey(std::span<const std::uint8_t> png, cv::Mat& grey, cv::Mat& scratch, const ImageLimits& limits) {
  PngImage p;
  if (png_image_begin_read_from_memory(&p.image, png.data(), png.size()) == 0) {
    throw InputError(std::string("not a readable PNG (libpng: ") + p.image.message + ")");
  }
  check_image_size(p.image.width, p.image.height, limits);
  const bool colour = (p.image.format & PNG_FORMAT_FLAG_COLOR) != 0;
  const bool sixteen_bit = (p.image.format & PNG_FORMAT_FLAG_LINEAR) != 0;
  const auto rows = static_cast<int>(p.image.height);
  const auto cols = static_cast<int>(p.image.width);
  // Read 8-bit grey straight into the frame; anything else through scratch, as stored
  // (no gamma changes), then converted with OpenCV's weights.
  cv::Mat* target = &grey;
  if (!colour && !sixteen_bit) {
    p.image.format = PNG_FORMAT_GRAY;
    grey.create(rows, cols, CV_8UC1);
  } else {
    p.image.format = (colour ? PNG_FORMAT_RGB : PNG_FORMAT_GRAY) | (sixteen_bit ? PNG_FORMAT_FLAG_LINEAR : 0U);
    scratch.create(rows, cols, CV_MAKETYPE(sixteen_bit ? CV_16U : CV_8U, colour ? 3 : 1));
    target = &scratch;
  }
  target->setTo(0);  // an alpha channel is composited onto what the buffer holds: black
  const auto stride = static_cast<png_int_32>(target->step[0] / target->elemSize1());
  if (png_image_finish_read(&p.image, nullptr, target->data, stride, nullptr) == 0) {
    throw InputError(std::string("a damaged PNG (libpng: ") + p.image.message + ")");
  }
  if (target == &grey) return;
  if (colour) cv::cvtColor(scratch, scratch, cv::COLOR_RGB2GRAY);
  scratch.convertTo(grey, CV_8U, sixteen_bit ? 255.0 / 65535.0 : 1.0);
}

void encode_png_grey(const cv::Mat& grey, std::vector<std::uint8_t>& out) {
  if (grey.empty() || grey.type() != CV_8UC1) throw InputError("the PNG encoder takes 8-bit grey images (CV_8UC1)");
  PngImage p;
  p.image.width = static_cast<png_uint_32>(grey.cols);
  p.image.height = static_cast<png_uint_32>(grey.rows);
  p.image.format = PNG_FORMAT_GRAY;
  p.image.flags = PNG_IMAGE_FLAG_FAST;
  png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(p.image);
  out.resize(size);
  if (png_image_write_to_memory(&p.image, out.data(), &size, 0, grey.data, static_cast<png_int_32>(grey.step[0]),
                                nullptr) == 0) {
    throw SystemError(std::string("libpng: cannot encode a frame: ") + p.image.message, 0);
  }
  out.resize(size);
}

}  // namespace gyrod::codec
