#pragma once
// Netpbm grey and colour maps (PGM P2/P5, PPM P3/P6) to and from 8-bit grey. Written
// here, not taken from libnetpbm: its errors end the process (pm_error calls exit),
// which a daemon cannot have, and the format is a short header over raw samples.

#include <cstdint>
#include <span>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "codec/image_limits.hpp"

namespace gyrod::codec {

/// Decodes into `grey` (CV_8UC1); samples with a maxval other than 255 are scaled to
/// 0..255, colour converted with OpenCV's weights. Throws InputError naming what is wrong
/// (a size `limits` does not take before anything is allocated).
void decode_pnm_grey(std::span<const std::uint8_t> pnm, cv::Mat& grey, cv::Mat& scratch,
                     const ImageLimits& limits = {});

/// Encodes `grey` (CV_8UC1) as a binary PGM (P5, maxval 255) into `out`.
void encode_pgm(const cv::Mat& grey, std::vector<std::uint8_t>& out);

}  // namespace gyrod::codec
