#pragma once
// Turns a captured buffer into an 8-bit grey image (CV_8UC1): GREY as is (a view of
// the buffer, no copy), YUYV by taking the luma bytes, MJPEG by decoding the luma
// component only (libjpeg-turbo skips chroma IDCT and upsampling for grey output).
// Output goes into caller-owned buffers that are allocated once per frame size.
// A corrupt frame is a result, never an exception or a crash.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include <opencv2/core/mat.hpp>

#include "capture/pixel_format.hpp"
#include "codec/turbojpeg_handle.hpp"

namespace gyrod::capture {

enum class DecodeStatus { ok, too_small, corrupt_jpeg, wrong_size };

[[nodiscard]] std::string_view to_string(DecodeStatus status);

class GreyDecoder {
 public:
  GreyDecoder();

  /// Decodes `bytes` of `format`. GREY: `out` views `bytes` (stride bytes_per_line).
  /// YUYV, MJPEG: decoded into `scratch` (reallocated only when the size changes), and
  /// `out` views it. Any JPEG warning (corrupt data, premature end) rejects the frame.
  DecodeStatus decode(const FrameFormat& format, std::span<const std::uint8_t> bytes, cv::Mat& scratch, cv::Mat& out);

  /// libjpeg-turbo's message for the last rejected MJPEG frame (for logs).
  [[nodiscard]] const std::string& last_jpeg_error() const { return last_jpeg_error_; }

 private:
  codec::TurboJpegHandle jpeg_;
  std::string last_jpeg_error_;
};

}  // namespace gyrod::capture
