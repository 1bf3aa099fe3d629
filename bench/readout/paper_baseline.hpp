#pragma once
// The paper's readout (NOTES.md, section 3.2), as the baseline of the readout
// benchmark: a 21 x rows template (a 1-px dark line on white) matched over the
// pointer rows gives the integer position; inside that 21-px window the rows' profiles
// are averaged and a Gaussian on a constant ground is fitted (point-sampled, as a
// curve fit would do); columns near ticks are left out (the paper's shaded regions).

#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/readout/readout_config.hpp"

namespace gyrod::bench {

struct PaperReading {
  bool ok = false;
  int template_column = 0;  ///< integer position from template matching
  double position_px = 0.0;
};

class PaperBaseline {
 public:
  /// `tick_columns`: columns to leave out of the fit (empty: none).
  PaperBaseline(const core::readout::ReadoutConfig& config, std::vector<int> tick_columns);

  [[nodiscard]] PaperReading read(const cv::Mat& frame);

 private:
  core::readout::ReadoutConfig config_;
  std::vector<int> tick_columns_;
  cv::Mat template_;
  cv::Mat score_;
};

}  // namespace gyrod::bench
