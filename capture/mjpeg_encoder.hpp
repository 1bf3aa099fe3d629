#pragma once
// Encodes 8-bit grey frames as a UVC webcam's Motion-JPEG: YCbCr 4:2:2 with neutral
// chroma and, by default, without Huffman tables (UVC cameras leave them out; decoders
// fall back to the standard tables). Used by the fake device to offer MJPEG, and by
// tests and benchmarks.

#include <cstdint>
#include <span>
#include <vector>

#include "codec/turbojpeg_handle.hpp"

namespace gyrod::capture {

class MjpegEncoder {
 public:
  explicit MjpegEncoder(int quality = 90, bool huffman_tables = false);

  /// Returns the JPEG (valid until the next call). Throws SystemError if libjpeg-turbo fails.
  std::span<const std::uint8_t> encode(const std::uint8_t* grey, int width, int stride, int height);

 private:
  codec::TurboJpegHandle jpeg_;
  int quality_;
  bool huffman_tables_;
  std::vector<std::uint8_t> chroma_;
  std::vector<std::uint8_t> jpeg_buffer_;
  std::vector<std::uint8_t> stripped_;
};

/// Copies `jpeg` without its DHT segments into `out` (false if the marker structure is broken).
bool strip_huffman_tables(std::span<const std::uint8_t> jpeg, std::vector<std::uint8_t>& out);

}  // namespace gyrod::capture
