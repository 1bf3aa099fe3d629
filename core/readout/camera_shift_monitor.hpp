#pragma once
// Watches the scale's tick comb during a measurement: a camera that moves relative to
// the display moves every tick by the same amount. The comb's position modulo the
// pitch (tick_comb.hpp) is compared with the first check of the measurement; between
// checks the shift is unwrapped, so it is followed as long as it changes by less than
// half a pitch from one check to the next. A larger jump in one go is seen modulo the
// pitch (ticks all look alike): recalibrate the scale after a knock.

#include <array>
#include <limits>

#include <opencv2/core/mat.hpp>

#include "core/readout/column_profile.hpp"
#include "core/readout/readout_config.hpp"
#include "core/readout/tick_comb.hpp"

namespace gyrod::core::readout {

struct CameraShift {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  bool valid = false;             ///< a comb was measured in this check
  double shift_px = kNaN;         ///< since the reference check (the first of the measurement)
  double shift_sd_px = kNaN;      ///< scatter of recent checks (NaN until 5 checks)
  double scale_offset_px = kNaN;  ///< ticks against the configured scale: (tick - zero_px) wrapped to +-pitch/2
  double comb_amplitude_dn = kNaN;
  bool moved = false;  ///< |shift_px| > threshold
};

class CameraShiftMonitor {
 public:
  /// Ticks must show in `tick_rows` of the frames; `min_amplitude_dn` is the comb
  /// amplitude below which a check is not trusted.
  CameraShiftMonitor(const ScaleConfig& scale, PixelRange tick_rows, Polarity polarity, double threshold_px,
                     double min_amplitude_dn = 1.0);

  /// Allocates for frames `width` columns wide.
  void reserve(int width);

  /// One check on `frame` (CV_8UC1, rows inside); `exclude` are columns to leave out
  /// (the pointer, if it crosses the tick rows). Returns the latest state.
  const CameraShift& update(const cv::Mat& frame, PixelRange exclude);

  /// Forgets the reference: the next check defines zero shift.
  void reset();

  [[nodiscard]] const CameraShift& last() const { return last_; }
  [[nodiscard]] PixelRange tick_rows() const { return rows_; }

 private:
  static constexpr std::size_t kHistory = 16;
  static constexpr double kNaN = CameraShift::kNaN;
  double recent_scatter(double shift_px);

  ScaleConfig scale_;
  PixelRange rows_;
  Polarity polarity_;
  double threshold_px_;
  double min_amplitude_dn_;
  ColumnProfile profile_;
  TickComb comb_;
  bool has_reference_ = false;
  double reference_offset_px_ = 0.0;
  double unwrapped_shift_px_ = 0.0;
  std::array<double, kHistory> differences_{};  // |change| between successive checks
  std::size_t difference_count_ = 0;
  std::size_t next_difference_ = 0;
  bool has_last_shift_ = false;
  double last_shift_px_ = 0.0;
  CameraShift last_;
};

}  // namespace gyrod::core::readout
