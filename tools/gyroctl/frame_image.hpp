#pragma once
// The frame `gyroctl calibrate-scale` reads, as 8-bit grey: an image file (PNG, JPEG,
// PGM, anything OpenCV's imread takes), the first frame of an image-sequence directory
// (docs/image-sequence.md), or the first frame of a native recording
// (docs/recording-format.md), decoded as gyrod decodes it.

#include <string>

#include <opencv2/core/mat.hpp>

namespace gyrod::tools::gyroctl {

struct LoadedFrame {
  cv::Mat grey;             ///< CV_8UC1
  std::string description;  ///< what was read, e.g. "first frame of recording X (seq 0, MJPG)"
};

/// Throws InputError naming `path` and what it accepts.
[[nodiscard]] LoadedFrame load_first_frame(const std::string& path);

}  // namespace gyrod::tools::gyroctl
