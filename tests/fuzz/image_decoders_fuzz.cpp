// Each image decoder (PNG, JPEG with its Exif orientation, PGM/PPM) and the camera
// buffer decoder (GREY, YUYV, MJPEG): any bytes are a grey image within the size cap
// or an InputError (a DecodeStatus for camera buffers); never a crash, never an
// allocation a header asked for beyond the cap.
#include <opencv2/core/mat.hpp>

#include "capture/grey_decoder.hpp"
#include "capture/pixel_format.hpp"
#include "codec/image_limits.hpp"
#include "codec/jpeg_codec.hpp"
#include "codec/png_codec.hpp"
#include "codec/pnm_codec.hpp"
#include "core/error.hpp"
#include "tests/fuzz/fuzz_target.hpp"

namespace {

[[maybe_unused]] void require_grey_within_cap(const cv::Mat& grey) {
  gyrod::fuzz::require(grey.type() == CV_8UC1 && !grey.empty(), "a decoded image that is not 8-bit grey");
  gyrod::fuzz::require(static_cast<std::uint64_t>(grey.total()) <= gyrod::codec::kMaxImagePixels,
                       "an image beyond the size cap");
}

}  // namespace

#if !defined(GYROD_LIBFUZZER) || defined(GYROD_FUZZ_ONLY_png_decoder)
GYROD_FUZZ_TARGET(png_decoder) {
  cv::Mat grey;
  cv::Mat scratch;
  try {
    gyrod::codec::decode_png_grey({data, size}, grey, scratch);
    require_grey_within_cap(grey);
  } catch (const gyrod::InputError&) {
  }
  return 0;
}
#endif

#if !defined(GYROD_LIBFUZZER) || defined(GYROD_FUZZ_ONLY_jpeg_decoder)
GYROD_FUZZ_TARGET(jpeg_decoder) {
  static gyrod::codec::JpegCodec codec;
  cv::Mat grey;
  try {
    codec.decode_grey({data, size}, grey);
    require_grey_within_cap(grey);
  } catch (const gyrod::InputError&) {
  }
  return 0;
}
#endif

#if !defined(GYROD_LIBFUZZER) || defined(GYROD_FUZZ_ONLY_pnm_decoder)
GYROD_FUZZ_TARGET(pnm_decoder) {
  cv::Mat grey;
  cv::Mat scratch;
  try {
    gyrod::codec::decode_pnm_grey({data, size}, grey, scratch);
    require_grey_within_cap(grey);
  } catch (const gyrod::InputError&) {
  }
  return 0;
}
#endif

#if !defined(GYROD_LIBFUZZER) || defined(GYROD_FUZZ_ONLY_camera_buffer_decoder)
// The first byte picks the camera format (64 x 48); the rest is the buffer.
GYROD_FUZZ_TARGET(camera_buffer_decoder) {
  using gyrod::capture::PixelFormat;
  if (size == 0) return 0;
  static constexpr PixelFormat kFormats[] = {PixelFormat::grey, PixelFormat::yuyv, PixelFormat::mjpeg};
  const PixelFormat format = kFormats[data[0] % 3];
  static gyrod::capture::GreyDecoder decoder;
  cv::Mat scratch;
  cv::Mat grey;
  const auto status =
      decoder.decode(gyrod::capture::packed_format(format, 64, 48), {data + 1, size - 1}, scratch, grey);
  if (status == gyrod::capture::DecodeStatus::ok) {
    gyrod::fuzz::require(grey.cols == 64 && grey.rows == 48, "a decoded camera frame of another size");
  }
  return 0;
}
#endif
