#pragma once
// How large an image gyrod decodes, checked from the file's header before any pixel
// memory is allocated: a 1 kB PNG may declare 100000 x 100000 pixels (10 GB). Every
// decoder takes ImageLimits: the hard cap always applies, and where the frame size is
// known (the configured camera size, an image sequence's first frame) an image of
// another size is refused before it is decoded, not after.

#include <cstdint>

namespace gyrod::codec {

/// Longest side, px: camera.width_px and camera.height_px go up to this too.
inline constexpr std::uint32_t kMaxImageSidePx = 8192;
/// Most pixels of one image (a 24-megapixel photo); with 16-bit colour decoding that
/// is ~150 MB of scratch at worst, within the unit's MemoryMax=256M.
inline constexpr std::uint64_t kMaxImagePixels = 24'000'000;

struct ImageLimits {
  std::uint32_t width_px = 0;   ///< the only width taken; 0: any up to the cap
  std::uint32_t height_px = 0;  ///< the only height taken; 0: any up to the cap
};

/// Throws InputError if an image of `width_px` x `height_px` is empty, beyond the cap
/// or not the size `limits` expects; the message says which.
void check_image_size(std::uint32_t width_px, std::uint32_t height_px, const ImageLimits& limits);

}  // namespace gyrod::codec
