#include "core/readout/tick_comb.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gyrod::core::readout {

double wrap_to_pitch(double shift_px, double pitch_px) {
  double w = std::fmod(shift_px, pitch_px);
  if (w > 0.5 * pitch_px) {
    w -= pitch_px;
  } else if (w <= -0.5 * pitch_px) {
    w += pitch_px;
  }
  return w;
}

void TickComb::configure(double pitch_px, int width) {
  pitch_px_ = pitch_px;
  half_pitch_ = std::max(1, static_cast<int>(std::lround(0.5 * pitch_px)));
  const auto n = static_cast<std::size_t>(std::max(width, 0));
  cos_.resize(n);
  sin_.resize(n);
  const double omega = 2.0 * std::numbers::pi / pitch_px;
  for (std::size_t x = 0; x < n; ++x) {
    cos_[x] = std::cos(omega * static_cast<double>(x));
    sin_[x] = std::sin(omega * static_cast<double>(x));
  }
}

CombMeasurement TickComb::measure(std::span<const double> profile, PixelRange columns, PixelRange exclude,
                                  Polarity polarity) const {
  CombMeasurement m;
  const int width = static_cast<int>(std::min(profile.size(), cos_.size()));
  const int d = half_pitch_;
  const int lo = std::max(columns.begin, 0) + d;
  const int hi = std::min(columns.end, width) - d;
  // Darkness for dark ticks, brightness for bright ones: ticks become peaks.
  const double sign = polarity == Polarity::dark ? -1.0 : 1.0;
  auto high_pass = [&](int x) {
    const auto i = static_cast<std::size_t>(x);
    return sign *
           (profile[i] - 0.5 * (profile[i - static_cast<std::size_t>(d)] + profile[i + static_cast<std::size_t>(d)]));
  };
  // h(x) uses x - d .. x + d; leave out every h that touches the excluded columns.
  auto excluded = [&](int x) { return !exclude.empty() && x + d >= exclude.begin && x - d < exclude.end; };
  double re = 0.0;
  double im = 0.0;
  int n = 0;
  for (int x = lo; x < hi; ++x) {
    if (excluded(x)) continue;
    const double h = high_pass(x);
    re += h * cos_[static_cast<std::size_t>(x)];
    im -= h * sin_[static_cast<std::size_t>(x)];
    ++n;
  }
  m.columns_used = n;
  if (n < 3 * d) {
    return m;
  }
  // Gain of the high-pass at the tick frequency, and the Fourier normalisation.
  const double gain = 1.0 - std::cos(2.0 * std::numbers::pi * d / pitch_px_);
  const double magnitude = std::hypot(re, im);
  m.amplitude_dn = 2.0 * magnitude / (n * gain);
  double offset = -std::atan2(im, re) * pitch_px_ / (2.0 * std::numbers::pi);
  offset = std::fmod(offset, pitch_px_);
  if (offset < 0.0) {
    offset += pitch_px_;
  }
  m.offset_px = offset;
  m.valid = magnitude > 0.0;
  return m;
}

CombMeasurement TickComb::detect(std::span<const double> profile, PixelRange columns, PixelRange exclude,
                                 Polarity polarity, double min_amplitude_dn) const {
  const int middle = (columns.begin + columns.end) / 2;
  const CombMeasurement left = measure(profile, {columns.begin, middle}, exclude, polarity);
  const CombMeasurement right = measure(profile, {middle, columns.end}, exclude, polarity);
  CombMeasurement whole = measure(profile, columns, exclude, polarity);
  const bool both =
      left.valid && right.valid && left.amplitude_dn >= min_amplitude_dn && right.amplitude_dn >= min_amplitude_dn;
  const bool same_phase = std::abs(wrap_to_pitch(left.offset_px - right.offset_px, pitch_px_)) < 0.1 * pitch_px_;
  whole.valid = whole.valid && both && same_phase && whole.amplitude_dn >= min_amplitude_dn;
  return whole;
}

void TickComb::mask_ticks(double offset_px, double half_width_px, std::span<std::uint8_t> use) const {
  if (half_width_px <= 0.0) {
    return;
  }
  const int n = static_cast<int>(use.size());
  for (double tick = std::fmod(offset_px, pitch_px_) - pitch_px_; tick < n + pitch_px_; tick += pitch_px_) {
    const int first = std::max(0, static_cast<int>(std::ceil(tick - half_width_px)));
    const int last = std::min(n - 1, static_cast<int>(std::floor(tick + half_width_px)));
    for (int x = first; x <= last; ++x) {
      if (std::abs(x - tick) < half_width_px) {
        use[static_cast<std::size_t>(x)] = 0;
      }
    }
  }
}

}  // namespace gyrod::core::readout

namespace gyrod::core::readout {

PixelRange tick_free_rows(const TickComb& comb, const cv::Mat& frame, PixelRange rows, PixelRange columns,
                          PixelRange exclude, Polarity polarity, double min_amplitude_dn, int min_rows,
                          std::span<double> scratch) {
  // Two passes over the rows: the strongest comb first, then the runs below a tenth of it.
  auto amplitude = [&](int y) {
    const std::uint8_t* pixel = frame.ptr<std::uint8_t>(y);
    for (int x = columns.begin; x < columns.end; ++x) scratch[static_cast<std::size_t>(x)] = pixel[x];
    const CombMeasurement m = comb.measure(scratch, columns, exclude, polarity);
    return m.valid ? m.amplitude_dn : 0.0;
  };
  double strongest = 0.0;
  for (int y = rows.begin; y < rows.end; ++y) strongest = std::max(strongest, amplitude(y));
  if (strongest < min_amplitude_dn) {
    return {};
  }
  const double limit = 0.1 * strongest;
  PixelRange best{};
  int run_begin = -1;
  for (int y = rows.begin; y <= rows.end; ++y) {
    const bool free = y < rows.end && amplitude(y) < limit;
    if (free && run_begin < 0) {
      run_begin = y;
    } else if (!free && run_begin >= 0) {
      PixelRange run{run_begin, y};
      if (run.begin > rows.begin) ++run.begin;  // borders a tick row above
      if (run.end < rows.end) --run.end;        // borders a tick row below
      if (run.size() > best.size()) best = run;
      run_begin = -1;
    }
  }
  return best.size() >= min_rows ? best : PixelRange{};
}

}  // namespace gyrod::core::readout
