#include "capture/pixel_format.hpp"

#include <algorithm>
#include <cctype>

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

}  // namespace gyrod::capture
