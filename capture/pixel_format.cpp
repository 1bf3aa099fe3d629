#include "capture/pixel_format.hpp"

#include <algorithm>
#include <cctype>

#include "codec/image_limits.hpp"
#include "core/error.hpp"

namespace gyrod::capture {

std::string fourcc_string(std::uint32_t fourcc) {
  std::string text(4, ' ');
  for (int i = 0; i < 4; ++i) {
    const auto c = static_cast<char>((fourcc >> (8 * i)) & 0xFF);
    text[static_cast<std::size_t>(i)] = std::isprint(static_cast<unsigned char>(c)) != 0 ? c : '.';
  }
  return text;
}

std::optional<PixelFormat> pixel_format_from_fourcc(std::uint32_t fourcc) {
  switch (fourcc) {
    case V4L2_PIX_FMT_GREY:
      return PixelFormat::grey;
    case V4L2_PIX_FMT_YUYV:
      return PixelFormat::yuyv;
    case V4L2_PIX_FMT_MJPEG:
    case V4L2_PIX_FMT_JPEG:
      return PixelFormat::mjpeg;
    default:
      return std::nullopt;
  }
}

PixelFormat parse_pixel_format(std::string_view text, std::string_view field) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == "grey" || lower == "gray") return PixelFormat::grey;
  if (lower == "yuyv") return PixelFormat::yuyv;
  if (lower == "mjpeg" || lower == "mjpg" || lower == "jpeg") return PixelFormat::mjpeg;
  throw InputError(std::string(field) + " '" + std::string(text) +
                   "' is not a pixel format gyrod decodes: use grey, yuyv or mjpeg");
}

std::string_view to_string(PixelFormat format) {
  switch (format) {
    case PixelFormat::grey:
      return "grey";
    case PixelFormat::yuyv:
      return "yuyv";
    case PixelFormat::mjpeg:
      return "mjpeg";
  }
  return "?";
}

std::uint32_t bytes_per_pixel(PixelFormat format) {
  switch (format) {
    case PixelFormat::grey:
      return 1;
    case PixelFormat::yuyv:
      return 2;
    case PixelFormat::mjpeg:
      return 0;
  }
  return 0;
}

FrameFormat packed_format(PixelFormat format, std::uint32_t width_px, std::uint32_t height_px) {
  FrameFormat f;
  f.pixel_format = format;
  f.fourcc = static_cast<std::uint32_t>(format);
  f.width_px = width_px;
  f.height_px = height_px;
  f.bytes_per_line = width_px * bytes_per_pixel(format);
  // MJPEG: a UVC camera announces its own maximum; 2 bytes per pixel bounds any sane JPEG.
  f.size_image = format == PixelFormat::mjpeg ? width_px * height_px * 2 : f.bytes_per_line * height_px;
  return f;
}

void validate_frame_format(const FrameFormat& f, std::string_view what) {
  const std::string prefix = std::string(what) + ": ";
  try {
    codec::check_image_size(f.width_px, f.height_px, {});
  } catch (const InputError& e) {
    throw InputError(prefix + "its frames: " + e.what());
  }
  const std::uint64_t row = static_cast<std::uint64_t>(f.width_px) * bytes_per_pixel(f.pixel_format);
  if (f.pixel_format != PixelFormat::mjpeg && (f.bytes_per_line < row || f.bytes_per_line > 4 * row + 1024)) {
    throw InputError(prefix + std::to_string(f.bytes_per_line) + " bytes per line for " + std::to_string(f.width_px) +
                     " px wide " + std::string(to_string(f.pixel_format)) + " frames");
  }
  const std::uint64_t frame =
      f.pixel_format == PixelFormat::mjpeg ? 1 : static_cast<std::uint64_t>(f.bytes_per_line) * f.height_px;
  if (f.size_image < frame || f.size_image > kMaxFrameBytes) {
    throw InputError(prefix + "a buffer size (size_image) of " + std::to_string(f.size_image) + " bytes for " +
                     std::to_string(f.width_px) + "x" + std::to_string(f.height_px) +
                     " frames (at least a frame, at most " + std::to_string(kMaxFrameBytes >> 20) + " MiB)");
  }
}

}  // namespace gyrod::capture
