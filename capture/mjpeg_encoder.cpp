#include "capture/mjpeg_encoder.hpp"

#include <cstring>
#include <string>

#include "core/error.hpp"

namespace gyrod::capture {

MjpegEncoder::MjpegEncoder(int quality, bool huffman_tables)
    : jpeg_(codec::make_jpeg_compressor()), quality_(quality), huffman_tables_(huffman_tables) {}

std::span<const std::uint8_t> MjpegEncoder::encode(const std::uint8_t* grey, int width, int stride, int height) {
  const int chroma_width = (width + 1) / 2;
  const auto chroma_bytes = static_cast<std::size_t>(chroma_width) * static_cast<std::size_t>(height);
  if (chroma_.size() != chroma_bytes) chroma_.assign(chroma_bytes, 128);
  const unsigned long capacity = tjBufSize(width, height, TJSAMP_422);
  if (jpeg_buffer_.size() < capacity) jpeg_buffer_.resize(capacity);
  const unsigned char* planes[3] = {grey, chroma_.data(), chroma_.data()};
  const int strides[3] = {stride, chroma_width, chroma_width};
  unsigned char* out = jpeg_buffer_.data();
  unsigned long size = capacity;
  if (tjCompressFromYUVPlanes(jpeg_.get(), planes, width, strides, height, TJSAMP_422, &out, &size, quality_,
                              TJFLAG_NOREALLOC) != 0) {
    throw SystemError(std::string("libjpeg-turbo: cannot encode a frame: ") + tjGetErrorStr2(jpeg_.get()), 0);
  }
  const std::span<const std::uint8_t> jpeg(jpeg_buffer_.data(), size);
  if (huffman_tables_ || !strip_huffman_tables(jpeg, stripped_)) return jpeg;
  return stripped_;
}

bool strip_huffman_tables(std::span<const std::uint8_t> jpeg, std::vector<std::uint8_t>& out) {
  out.resize(jpeg.size());  // never larger than the input
  std::size_t written = 0;
  auto append = [&](std::size_t from, std::size_t to) {
    std::memcpy(out.data() + written, jpeg.data() + from, to - from);
    written += to - from;
  };
  if (jpeg.size() < 4 || jpeg[0] != 0xFF || jpeg[1] != 0xD8) return false;
  append(0, 2);
  std::size_t at = 2;
  while (at + 4 <= jpeg.size()) {
    if (jpeg[at] != 0xFF) return false;
    const std::uint8_t marker = jpeg[at + 1];
    const std::size_t length = (static_cast<std::size_t>(jpeg[at + 2]) << 8) | jpeg[at + 3];
    if (length < 2 || at + 2 + length > jpeg.size()) return false;
    if (marker == 0xDA) {  // start of scan: the rest is entropy-coded data and EOI
      append(at, jpeg.size());
      out.resize(written);
      return true;
    }
    if (marker != 0xC4) append(at, at + 2 + length);
    at += 2 + length;
  }
  return false;
}

}  // namespace gyrod::capture
