#include "link/setting_average.hpp"

#include <cmath>

#include "core/north/angle_gon.hpp"

namespace gyrod::link {

namespace {

/// `hz` relative to `reference`, in (-200, 200].
double relative_gon(double hz, double reference) {
  double d = std::fmod(hz - reference, 400.0);
  if (d > 200.0) d -= 400.0;
  if (d <= -200.0) d += 400.0;
  return d;
}

}  // namespace

std::optional<SettingAverage> average_setting(std::span<const double> hz_gon, double spec_sigma_gon) {
  if (hz_gon.empty()) return std::nullopt;
  const double reference = hz_gon.front();
  double sum = 0.0;
  for (const double hz : hz_gon) sum += relative_gon(hz, reference);
  const auto n = static_cast<double>(hz_gon.size());
  const double mean_offset = sum / n;
  double squares = 0.0;
  for (const double hz : hz_gon) {
    const double d = relative_gon(hz, reference) - mean_offset;
    squares += d * d;
  }
  SettingAverage a;
  a.count = static_cast<int>(hz_gon.size());
  a.mean_gon = core::north::normalize_direction_gon(reference + mean_offset);
  a.spread_gon = hz_gon.size() > 1 ? std::sqrt(squares / (n - 1.0)) : 0.0;
  a.sigma_gon = std::sqrt(spec_sigma_gon * spec_sigma_gon + a.spread_gon * a.spread_gon / n);
  return a;
}

}  // namespace gyrod::link
