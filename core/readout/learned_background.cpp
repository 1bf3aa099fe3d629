#include "core/readout/learned_background.hpp"

#include <algorithm>
#include <cmath>

namespace gyrod::core::readout {

void LearnedBackground::reserve(int width) {
  const auto n = static_cast<std::size_t>(std::max(width, 0));
  value_.assign(n, 0.0);
  views_.assign(n, 0);
  anything_ = false;
}

void LearnedBackground::forget() {
  std::fill(views_.begin(), views_.end(), static_cast<std::uint16_t>(0));
  anything_ = false;
}

bool LearnedBackground::ready(PixelRange window) const {
  if (window.begin < 0 || window.end > static_cast<int>(views_.size()) || window.empty()) {
    return false;
  }
  return std::all_of(views_.begin() + window.begin, views_.begin() + window.end,
                     [](std::uint16_t v) { return v >= kMinViews; });
}

double LearnedBackground::learn(const ColumnProfile& profile, PixelRange columns, int pointer_column,
                                int exclusion_px) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const auto& mean = profile.mean();
  const auto& clipped = profile.clipped();
  const int lo = std::max(columns.begin, 0);
  const int hi = std::min(columns.end, static_cast<int>(views_.size()));
  auto learnable = [&](int x) {
    return std::abs(x - pointer_column) > exclusion_px && clipped[static_cast<std::size_t>(x)] == 0;
  };
  // This frame's illumination relative to the background's.
  double frame_sum = 0.0;
  double background_sum = 0.0;
  int shared = 0;
  for (int x = lo; x < hi; ++x) {
    const auto i = static_cast<std::size_t>(x);
    if (learnable(x) && views_[i] > 0) {
      frame_sum += mean[i];
      background_sum += value_[i];
      ++shared;
    }
  }
  double gain = 1.0;
  if (shared > 0) {
    if (!(background_sum > 0.0) || !(frame_sum > 0.0)) {
      return kNaN;
    }
    gain = frame_sum / background_sum;
  } else if (anything_) {
    return kNaN;  // no overlap with what was learned: cannot relate the illumination
  }
  double scatter_sum = 0.0;
  int scatter_count = 0;
  for (int x = lo; x < hi; ++x) {
    if (!learnable(x)) {
      continue;
    }
    const auto i = static_cast<std::size_t>(x);
    if (views_[i] >= kMinViews) {
      const double d = mean[i] - gain * value_[i];
      scatter_sum += d * d;
      ++scatter_count;
    }
    const double value = mean[i] / gain;
    const int views = std::min<int>(views_[i] + 1, kMemory);
    value_[i] = views_[i] == 0 ? value : value_[i] + (value - value_[i]) / views;
    views_[i] = static_cast<std::uint16_t>(std::min<int>(views_[i] + 1, 65535));
    anything_ = true;
  }
  if (scatter_count < 4) {
    return kNaN;
  }
  // The background carries 1/memory of that variance; the gain was fitted to the same
  // columns (one degree of freedom).
  return scatter_sum / (scatter_count - 1) / (1.0 + 1.0 / kMemory);
}

void LearnedBackground::shape(PixelRange window, std::span<double> out) const {
  double sum = 0.0;
  for (int x = window.begin; x < window.end; ++x) sum += value_[static_cast<std::size_t>(x)];
  const double scale = window.size() / sum;
  for (int x = window.begin; x < window.end; ++x) {
    out[static_cast<std::size_t>(x - window.begin)] = value_[static_cast<std::size_t>(x)] * scale;
  }
}

}  // namespace gyrod::core::readout
