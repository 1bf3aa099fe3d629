#pragma once
// Row-band column profile: the mean grey value of each column over a band of rows (the
// paper's averaged row profiles, section 3.2.2), and how many of the band's pixels are
// clipped at 255 in each column. Works on any CV_8UC1 header, including non-owning
// headers over a driver buffer with a row stride and ROIs of a larger image.

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/readout/readout_config.hpp"

namespace gyrod::core::readout {

class ColumnProfile {
 public:
  /// Sizes the buffers for frames `width` columns wide (the only allocation).
  void reserve(int width);
  [[nodiscard]] int width() const { return static_cast<int>(mean_.size()); }

  /// Fills columns [columns.begin, columns.end) from `rows` of `frame` (CV_8UC1, the
  /// caller checked type and bounds). Other columns keep stale values.
  void compute(const cv::Mat& frame, PixelRange rows, PixelRange columns);

  [[nodiscard]] const std::vector<double>& mean() const { return mean_; }
  [[nodiscard]] const std::vector<std::uint16_t>& clipped() const { return clipped_; }
  [[nodiscard]] int rows() const { return rows_; }

 private:
  std::vector<std::uint32_t> sum_;
  std::vector<std::uint16_t> clipped_;
  std::vector<double> mean_;
  int rows_ = 0;
};

}  // namespace gyrod::core::readout
