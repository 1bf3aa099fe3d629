#pragma once
// Cheap checks of a dequeued buffer before it is handed on: bytesused against the
// format, and SOI/EOI markers for MJPEG (tiny, empty and cut-off JPEGs occur in the
// field). Runs on the capture thread; the full decode happens on the processing side.

#include <cstdint>
#include <span>
#include <string_view>

#include "capture/pixel_format.hpp"

namespace gyrod::capture {

enum class PayloadProblem { none, empty, too_small, too_large, no_jpeg_start, no_jpeg_end };

/// Smallest MJPEG payload taken for a frame: SOI, quantisation tables, SOF, SOS and EOI
/// alone need about this much; anything shorter is a "tiny" buffer.
inline constexpr std::size_t kMinJpegBytes = 125;

[[nodiscard]] PayloadProblem check_payload(const FrameFormat& format, std::span<const std::uint8_t> bytes,
                                           std::size_t buffer_length);

[[nodiscard]] std::string_view to_string(PayloadProblem problem);

}  // namespace gyrod::capture
