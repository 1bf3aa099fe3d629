#include "codec/image_kind.hpp"

#include <algorithm>
#include <array>

namespace gyrod::codec {

ImageKind image_kind(std::span<const std::uint8_t> bytes) {
  static constexpr std::array<std::uint8_t, 8> kPngSignature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (bytes.size() >= kPngSignature.size() && std::equal(kPngSignature.begin(), kPngSignature.end(), bytes.begin())) {
    return ImageKind::png;
  }
  if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) return ImageKind::jpeg;
  // The netpbm grey and colour maps, ASCII (P2, P3) and binary (P5, P6); bitmaps (P1, P4) are "other".
  if (bytes.size() >= 2 && bytes[0] == 'P' &&
      (bytes[1] == '2' || bytes[1] == '3' || bytes[1] == '5' || bytes[1] == '6')) {
    return ImageKind::pnm;
  }
  return ImageKind::other;
}

const char* to_string(ImageKind kind) {
  switch (kind) {
    case ImageKind::png:
      return "PNG";
    case ImageKind::jpeg:
      return "JPEG";
    case ImageKind::pnm:
      return "PGM/PPM";
    case ImageKind::other:
      break;
  }
  return "other";
}

}  // namespace gyrod::codec
