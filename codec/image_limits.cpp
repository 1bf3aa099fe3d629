#include "codec/image_limits.hpp"

#include <string>

#include "core/error.hpp"

namespace gyrod::codec {

void check_image_size(std::uint32_t width_px, std::uint32_t height_px, const ImageLimits& limits) {
  const std::string size = std::to_string(width_px) + "x" + std::to_string(height_px);
  if (width_px == 0 || height_px == 0) throw InputError("image size " + size + ": no pixels to read");
  if (width_px > kMaxImageSidePx || height_px > kMaxImageSidePx ||
      static_cast<std::uint64_t>(width_px) * height_px > kMaxImagePixels) {
    throw InputError("an image of " + size + " pixels is larger than gyrod reads (at most " +
                     std::to_string(kMaxImageSidePx) + " px a side and " + std::to_string(kMaxImagePixels / 1000000) +
                     " megapixels)");
  }
  if ((limits.width_px != 0 && width_px != limits.width_px) ||
      (limits.height_px != 0 && height_px != limits.height_px)) {
    throw InputError("an image of " + size + " pixels where the frames are " + std::to_string(limits.width_px) + "x" +
                     std::to_string(limits.height_px));
  }
}

}  // namespace gyrod::codec
