#pragma once
// A photo's Exif orientation (phones store frames sideways and say so in a tag): read
// with libexif, applied as OpenCV's imread applies it, so a frame is read upright.

#include <cstdint>
#include <span>

#include <opencv2/core/mat.hpp>

namespace gyrod::codec {

/// The Exif Orientation tag (1..8) of a JPEG file's bytes; 1 (upright) when there is none.
[[nodiscard]] int exif_orientation(std::span<const std::uint8_t> jpeg);

/// Turns `image` upright for `orientation` (1..8, TIFF 6.0 / Exif 2.3 meaning); other
/// values leave it as it is.
void apply_exif_orientation(int orientation, cv::Mat& image);

}  // namespace gyrod::codec
