#include "core/fit/overtone_search.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include <unsupported/Eigen/FFT>

namespace gyrod::core::fit {

std::optional<OvertoneStart> find_overtone(std::span<const double> t_s, std::span<const double> residual_incr,
                                           const OvertoneSearch& search) {
  const std::size_t n = t_s.size();
  if (n < 64 || residual_incr.size() != n || !(search.frame_interval_s > 0.0)) return std::nullopt;
  const double dt = search.frame_interval_s;
  // Grid of the most recent samples that fit into half the (zero-padded) transform.
  std::size_t grid = 1;
  while (grid < 2 * static_cast<std::size_t>((t_s[n - 1] - t_s[0]) / dt + 1.5) &&
         grid < static_cast<std::size_t>(search.max_points)) {
    grid *= 2;
  }
  const double window_s = static_cast<double>(grid / 2) * dt;
  std::size_t first = 0;
  while (first < n && t_s[n - 1] - t_s[first] >= window_s) ++first;
  if (n - first < 64) return std::nullopt;
  const double t0 = t_s[first];
  std::vector<double> samples(grid, 0.0);
  for (std::size_t i = first; i < n; ++i) {
    const auto k = static_cast<std::size_t>(std::lround((t_s[i] - t0) / dt));
    if (k < grid) samples[k] += residual_incr[i];
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, samples);
  const double bin_rad_s = 2.0 * std::numbers::pi / (static_cast<double>(grid) * dt);
  const auto k_lo = static_cast<std::size_t>(std::max(1.0, std::ceil(search.min_rad_s / bin_rad_s)));
  const auto k_hi = std::min(grid / 2 - 1, static_cast<std::size_t>(std::floor(search.max_rad_s / bin_rad_s)));
  if (k_hi <= k_lo + 8) return std::nullopt;
  std::vector<double> power(k_hi - k_lo + 1);
  std::size_t peak = k_lo;
  for (std::size_t k = k_lo; k <= k_hi; ++k) {
    power[k - k_lo] = std::norm(spectrum[k]);
    if (power[k - k_lo] > power[peak - k_lo]) peak = k;
  }
  std::vector<double> sorted = power;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  const double ratio = median > 0.0 ? power[peak - k_lo] / median : 0.0;
  if (!(ratio >= search.min_peak_to_median) || peak <= k_lo || peak >= k_hi) return std::nullopt;
  // Parabola through the log powers of the peak and its neighbours.
  const double lm = std::log(power[peak - 1 - k_lo]);
  const double l0 = std::log(power[peak - k_lo]);
  const double lp = std::log(power[peak + 1 - k_lo]);
  const double denom = lm - 2.0 * l0 + lp;
  const double shift = denom < 0.0 ? std::clamp(0.5 * (lm - lp) / denom, -0.5, 0.5) : 0.0;
  OvertoneStart out;
  out.omega_rad_s = (static_cast<double>(peak) + shift) * bin_rad_s;
  out.peak_to_median = ratio;
  // Cosine and sine amplitudes on the real timestamps of the window.
  double cc = 0.0;
  double cs = 0.0;
  double ss = 0.0;
  double rc = 0.0;
  double rs = 0.0;
  for (std::size_t i = first; i < n; ++i) {
    const double c = std::cos(out.omega_rad_s * t_s[i]);
    const double s = std::sin(out.omega_rad_s * t_s[i]);
    cc += c * c;
    cs += c * s;
    ss += s * s;
    rc += residual_incr[i] * c;
    rs += residual_incr[i] * s;
  }
  const double det = cc * ss - cs * cs;
  if (!(det > 0.0)) return std::nullopt;
  out.cos_incr = (ss * rc - cs * rs) / det;
  out.sin_incr = (cc * rs - cs * rc) / det;
  return out;
}

}  // namespace gyrod::core::fit
