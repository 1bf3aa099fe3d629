#pragma once
// The pixel formats gyrod captures and decodes to 8-bit grey, and the frame geometry a
// driver grants (V4L2 single-planar capture).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <linux/videodev2.h>

namespace gyrod::capture {

enum class PixelFormat : std::uint32_t {
  grey = V4L2_PIX_FMT_GREY,   ///< 8-bit luma, used as is
  yuyv = V4L2_PIX_FMT_YUYV,   ///< packed 4:2:2, luma extracted
  mjpeg = V4L2_PIX_FMT_MJPEG  ///< Motion-JPEG, luma decoded only
};

/// What a driver granted (VIDIOC_S_FMT read back) or what a recording holds.
struct FrameFormat {
  PixelFormat pixel_format = PixelFormat::grey;
  std::uint32_t fourcc = V4L2_PIX_FMT_GREY;  ///< as the driver reported it (MJPG or JPEG for mjpeg)
  std::uint32_t width_px = 0;
  std::uint32_t height_px = 0;
  std::uint32_t bytes_per_line = 0;  ///< 0 for compressed formats
  std::uint32_t size_image = 0;      ///< the driver's maximum payload per buffer

  /// The same frames: everything but size_image, a buffer size that drivers (and one
  /// driver across a reopen, for MJPEG) choose freely and that says nothing of the pixels.
  friend bool operator==(const FrameFormat& a, const FrameFormat& b) {
    return a.pixel_format == b.pixel_format && a.fourcc == b.fourcc && a.width_px == b.width_px &&
           a.height_px == b.height_px && a.bytes_per_line == b.bytes_per_line;
  }
};

/// "GREY", "YUYV", "MJPG", or the four printable characters of any other fourcc.
[[nodiscard]] std::string fourcc_string(std::uint32_t fourcc);

/// The gyrod format for a driver fourcc; JPEG counts as MJPEG. nullopt if not supported.
[[nodiscard]] std::optional<PixelFormat> pixel_format_from_fourcc(std::uint32_t fourcc);

/// Parses "grey", "yuyv", "mjpeg" (any case; also the fourccs GREY, YUYV, MJPG).
/// Throws InputError naming `field` and the accepted values.
[[nodiscard]] PixelFormat parse_pixel_format(std::string_view text, std::string_view field = "format");

[[nodiscard]] std::string_view to_string(PixelFormat format);

/// Bytes per pixel of the packed uncompressed formats (1 GREY, 2 YUYV); 0 for MJPEG.
[[nodiscard]] std::uint32_t bytes_per_pixel(PixelFormat format);

/// The format a well-behaved driver reports for width x height (bytes_per_line, size_image).
[[nodiscard]] FrameFormat packed_format(PixelFormat format, std::uint32_t width_px, std::uint32_t height_px);

/// Largest buffer a frame may need (a recording's payload limit too).
inline constexpr std::uint32_t kMaxFrameBytes = 64U << 20;

/// The one check of a frame format that did not come from a driver (a recording's
/// header, an image sequence, a video file): a size within codec/image_limits.hpp's
/// cap, rows at least as long as the pixels, a buffer size that holds a frame and is at
/// most kMaxFrameBytes. Throws InputError naming `what` and the bad field.
void validate_frame_format(const FrameFormat& format, std::string_view what);

}  // namespace gyrod::capture
