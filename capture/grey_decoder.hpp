#pragma once
// Turns a captured buffer into an 8-bit grey image (CV_8UC1): GREY as is (a view of
// the buffer, no copy), YUYV by taking the luma bytes, MJPEG by decoding the luma
// component only (libjpeg-turbo skips chroma IDCT and upsampling for grey output).
// Output goes into caller-owned buffers that are allocated once per frame size.
// A corrupt frame is a result, never an exception or a crash.
//
// MJPEG band decode: given the rows a consumer reads (readout_rows() below for the
// pointer readout), only those rows are decoded (codec/jpeg_band_decoder.hpp), bit for
// bit as a full decode has them; every other row of the image is set to
// kOutsideBandDn, so nothing stale or half-decoded can pass for pixels there. Damage
// below the last band row is not seen then (those bytes are not decoded). GREY and
// YUYV are always whole (a view, or a copy that costs less than deciding).

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include <opencv2/core/mat.hpp>

#include "capture/pixel_format.hpp"
#include "codec/jpeg_band_decoder.hpp"
#include "codec/row_bands.hpp"
#include "codec/turbojpeg_handle.hpp"

namespace gyrod::core::readout {
class PointerReadout;
struct PointerReading;
}  // namespace gyrod::core::readout

namespace gyrod::capture {

enum class DecodeStatus { ok, too_small, corrupt_jpeg, wrong_size };

[[nodiscard]] std::string_view to_string(DecodeStatus status);

/// What the rows of an MJPEG frame outside the decoded band hold.
inline constexpr std::uint8_t kOutsideBandDn = 0;

class GreyDecoder {
 public:
  GreyDecoder();

  /// Decodes `bytes` of `format`. GREY: `out` views `bytes` (stride bytes_per_line).
  /// YUYV, MJPEG: decoded into `scratch` (reallocated only when the size changes), and
  /// `out` views it. Any JPEG warning (corrupt data, premature end) rejects the frame.
  /// `rows` (MJPEG only; empty: all): decode only these rows, the others are set to
  /// kOutsideBandDn.
  DecodeStatus decode(const FrameFormat& format, std::span<const std::uint8_t> bytes, cv::Mat& scratch, cv::Mat& out,
                      const codec::RowBands& rows = {});

  /// libjpeg-turbo's message for the last rejected MJPEG frame (for logs).
  [[nodiscard]] const std::string& last_jpeg_error() const { return last_jpeg_error_; }

 private:
  DecodeStatus decode_band(std::span<const std::uint8_t> bytes, int width, int height, const codec::RowBands& rows,
                           cv::Mat& scratch);

  codec::TurboJpegHandle jpeg_;
  codec::JpegBandDecoder band_;
  std::string last_jpeg_error_;
};

/// The rows `readout` reads in the frames after the one that gave `last`: its pointer
/// rows and its tick rows (configured, or found in the measurement's first frame).
/// Empty (decode everything) when `last` says the readout could not take its frame
/// (empty, wrong type or size). `last` must come from a frame read since the readout's
/// last reset(): the first frame after it is decoded whole (the tick rows may be
/// searched in it), which the caller sees to by decoding that frame without rows.
[[nodiscard]] codec::RowBands readout_rows(const core::readout::PointerReadout& readout,
                                           const core::readout::PointerReading& last);

}  // namespace gyrod::capture
