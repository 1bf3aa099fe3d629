#include "core/readout/camera_shift_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace gyrod::core::readout {

CameraShiftMonitor::CameraShiftMonitor(const ScaleConfig& scale, PixelRange tick_rows, Polarity polarity,
                                       double threshold_px, double min_amplitude_dn)
    : scale_(scale),
      rows_(tick_rows),
      polarity_(polarity),
      threshold_px_(threshold_px),
      min_amplitude_dn_(min_amplitude_dn) {}

void CameraShiftMonitor::reserve(int width) {
  profile_.reserve(width);
  comb_.configure(scale_.px_per_incr, width);
}

double CameraShiftMonitor::recent_scatter(double shift_px) {
  // Scatter of one check from the differences of successive checks, robustly (a step
  // of the camera is one outlier): 1.4826 median |d| / sqrt(2).
  if (has_last_shift_) {
    differences_[next_difference_] = std::abs(shift_px - last_shift_px_);
    next_difference_ = (next_difference_ + 1) % kHistory;
    difference_count_ = std::min(difference_count_ + 1, kHistory);
  }
  has_last_shift_ = true;
  last_shift_px_ = shift_px;
  if (difference_count_ < 4) {
    return kNaN;
  }
  std::array<double, kHistory> sorted = differences_;
  const auto end = sorted.begin() + static_cast<std::ptrdiff_t>(difference_count_);
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(difference_count_ / 2);
  std::nth_element(sorted.begin(), mid, end);
  return 1.4826 * *mid / std::sqrt(2.0);
}

void CameraShiftMonitor::reset() {
  has_last_shift_ = false;
  difference_count_ = 0;
  next_difference_ = 0;
  has_reference_ = false;
  unwrapped_shift_px_ = 0.0;
  last_ = CameraShift{};
}

const CameraShift& CameraShiftMonitor::update(const cv::Mat& frame, PixelRange exclude) {
  const int width = profile_.width();
  const PixelRange columns{0, width};
  profile_.compute(frame, rows_, columns);
  const CombMeasurement m = comb_.measure(profile_.mean(), columns, exclude, polarity_);
  CameraShift now = last_;
  now.valid = m.valid && m.amplitude_dn >= min_amplitude_dn_;
  now.comb_amplitude_dn = m.amplitude_dn;
  if (!now.valid) {
    last_ = now;
    return last_;
  }
  const double pitch = scale_.px_per_incr;
  now.scale_offset_px = wrap_to_pitch(m.offset_px - scale_.zero_px, pitch);
  if (!has_reference_) {
    has_reference_ = true;
    reference_offset_px_ = m.offset_px;
    unwrapped_shift_px_ = 0.0;
  } else {
    // Follow the shift continuously: the change since the last check, wrapped.
    const double wrapped = wrap_to_pitch(m.offset_px - reference_offset_px_, pitch);
    unwrapped_shift_px_ += wrap_to_pitch(wrapped - unwrapped_shift_px_, pitch);
  }
  now.shift_px = unwrapped_shift_px_;
  now.shift_sd_px = recent_scatter(now.shift_px);
  now.moved = std::abs(now.shift_px) > threshold_px_;
  last_ = now;
  return last_;
}

}  // namespace gyrod::core::readout
