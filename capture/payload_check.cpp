#include "capture/payload_check.hpp"

namespace gyrod::capture {

PayloadProblem check_payload(const FrameFormat& format, std::span<const std::uint8_t> bytes,
                             std::size_t buffer_length) {
  if (bytes.empty()) return PayloadProblem::empty;
  if (bytes.size() > buffer_length) return PayloadProblem::too_large;
  if (format.pixel_format == PixelFormat::mjpeg) {
    if (bytes.size() < kMinJpegBytes) return PayloadProblem::too_small;
    if (bytes[0] != 0xFF || bytes[1] != 0xD8) return PayloadProblem::no_jpeg_start;
    // Some cameras pad the payload with zeros after EOI.
    std::size_t end = bytes.size();
    while (end > 2 && bytes[end - 1] == 0x00) --end;
    if (end < 4 || bytes[end - 2] != 0xFF || bytes[end - 1] != 0xD9) return PayloadProblem::no_jpeg_end;
    return PayloadProblem::none;
  }
  // Uncompressed: every row up to the last pixel of the last row must be there.
  const std::size_t needed = static_cast<std::size_t>(format.bytes_per_line) * (format.height_px - 1) +
                             static_cast<std::size_t>(format.width_px) * bytes_per_pixel(format.pixel_format);
  if (format.height_px == 0 || bytes.size() < needed) return PayloadProblem::too_small;
  return PayloadProblem::none;
}

std::string_view to_string(PayloadProblem problem) {
  switch (problem) {
    case PayloadProblem::none:
      return "ok";
    case PayloadProblem::empty:
      return "empty buffer (bytesused 0)";
    case PayloadProblem::too_small:
      return "buffer too small for the format";
    case PayloadProblem::too_large:
      return "bytesused larger than the buffer";
    case PayloadProblem::no_jpeg_start:
      return "MJPEG without SOI marker";
    case PayloadProblem::no_jpeg_end:
      return "MJPEG without EOI marker (cut short)";
  }
  return "?";
}

}  // namespace gyrod::capture
