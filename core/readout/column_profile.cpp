#include "core/readout/column_profile.hpp"

#include <algorithm>

namespace gyrod::core::readout {

void ColumnProfile::reserve(int width) {
  const auto n = static_cast<std::size_t>(std::max(width, 0));
  sum_.assign(n, 0);
  clipped_.assign(n, 0);
  mean_.assign(n, 0.0);
}

void ColumnProfile::compute(const cv::Mat& frame, PixelRange rows, PixelRange columns) {
  const int x0 = std::max(columns.begin, 0);
  const int x1 = std::min(columns.end, width());
  rows_ = rows.size();
  if (x1 <= x0 || rows_ <= 0) {
    return;
  }
  const auto count = static_cast<std::size_t>(x1 - x0);
  std::uint32_t* sum = sum_.data() + x0;
  std::uint16_t* clipped = clipped_.data() + x0;
  std::fill_n(sum, count, 0U);
  std::fill_n(clipped, count, static_cast<std::uint16_t>(0));
  for (int y = rows.begin; y < rows.end; ++y) {
    const std::uint8_t* pixel = frame.ptr<std::uint8_t>(y) + x0;
    for (std::size_t i = 0; i < count; ++i) {
      sum[i] += pixel[i];
      clipped[i] = static_cast<std::uint16_t>(clipped[i] + (pixel[i] == 255 ? 1 : 0));
    }
  }
  const double scale = 1.0 / rows_;
  double* mean = mean_.data() + x0;
  for (std::size_t i = 0; i < count; ++i) {
    mean[i] = sum[i] * scale;
  }
}

}  // namespace gyrod::core::readout
