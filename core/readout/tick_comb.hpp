#pragma once
// The scale's ticks seen as a comb of pitch p (px per increment) in a column profile:
// its amplitude and phase at the tick frequency 1/p, i.e. where the ticks sit modulo
// the pitch. Used to decide whether the pointer rows show ticks (tick masking), where
// to mask them, and to watch the camera move relative to the display.
//
// The profile is first high-passed, h(x) = p(x) - (p(x - d) + p(x + d)) / 2 with
// d = round(p / 2), which removes the ground and its gradient and doubles the comb's
// fundamental; then the Fourier component at 1/p over the columns in use is
//   F = sum_x w(x) h(x) exp(-2 pi i x / p),   ticks (as peaks) at x0 + m p, x0 = -arg(F) p / (2 pi)

#include <cstdint>
#include <span>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/readout/readout_config.hpp"

namespace gyrod::core::readout {

struct CombMeasurement {
  bool valid = false;
  double amplitude_dn = 0.0;  ///< amplitude of the tick-frequency component of h, DN
  double offset_px = 0.0;     ///< tick position modulo the pitch, in [0, pitch)
  int columns_used = 0;
};

class TickComb {
 public:
  /// Precomputes the phasors for frames `width` columns wide (the only allocation).
  void configure(double pitch_px, int width);
  [[nodiscard]] double pitch_px() const { return pitch_px_; }

  /// Measures the comb over profile columns in `columns`, leaving out `exclude` (the
  /// pointer and its surroundings). `profile` is indexed by image column.
  [[nodiscard]] CombMeasurement measure(std::span<const double> profile, PixelRange columns, PixelRange exclude,
                                        Polarity polarity) const;

  /// Whether the columns show a comb: amplitude >= min_amplitude_dn in both halves of
  /// `columns`, at the same phase (within a tenth of the pitch). One stray line (a
  /// second mark, a hair) shows in one half only. Returns the whole range's measurement
  /// (valid = false if no comb).
  [[nodiscard]] CombMeasurement detect(std::span<const double> profile, PixelRange columns, PixelRange exclude,
                                       Polarity polarity, double min_amplitude_dn) const;

  /// Marks columns whose centre lies within `half_width_px` of a tick at offset + m pitch
  /// as 0 in `use` (over all of `use`); others are left as they are.
  void mask_ticks(double offset_px, double half_width_px, std::span<std::uint8_t> use) const;

 private:
  double pitch_px_ = 0.0;
  int half_pitch_ = 1;
  std::vector<double> cos_;
  std::vector<double> sin_;
};

/// The largest run of rows in `rows` of `frame` that show no tick comb (amplitude
/// below a tenth of the strongest row's), shrunk by a row on each side that borders
/// tick rows (blur and JPEG blocks spill over); empty if the rows show no ticks at all
/// or fewer than `min_rows` are free. `exclude` (the pointer's columns) is left out;
/// `scratch` must hold frame.cols values.
[[nodiscard]] PixelRange tick_free_rows(const TickComb& comb, const cv::Mat& frame, PixelRange rows, PixelRange columns,
                                        PixelRange exclude, Polarity polarity, double min_amplitude_dn, int min_rows,
                                        std::span<double> scratch);

/// Wraps a shift into (-pitch/2, pitch/2].
[[nodiscard]] double wrap_to_pitch(double shift_px, double pitch_px);

}  // namespace gyrod::core::readout
