#pragma once
// PNG files to and from 8-bit grey with libpng's simplified API (no setjmp). Colour is
// converted as OpenCV converts it (0.299 R + 0.587 G + 0.114 B), 16-bit samples are
// scaled to 8 bits, palettes expanded.

#include <cstdint>
#include <span>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "codec/image_limits.hpp"

namespace gyrod::codec {

/// Decodes into `grey` (CV_8UC1), using `scratch` for colour or 16-bit files. Throws
/// InputError with libpng's reason, or before allocating anything for a size `limits`
/// does not take.
void decode_png_grey(std::span<const std::uint8_t> png, cv::Mat& grey, cv::Mat& scratch,
                     const ImageLimits& limits = {});

/// Encodes `grey` (CV_8UC1) into `out`, favouring speed over size (PNG is lossless at
/// any level). Throws InputError for a bad image, SystemError if libpng fails.
void encode_png_grey(const cv::Mat& grey, std::vector<std::uint8_t>& out);

}  // namespace gyrod::codec
