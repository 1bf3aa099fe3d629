#include "core/readout/tick_finder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace gyrod::core::readout {

namespace {

constexpr int kMaxTicks = 256;
// A tick is a local maximum of the sharpness above this share of the strongest one.
constexpr double kPeakShare = 0.15;
// How far a tick may lie from where the local pitch predicts it, in pitches.
constexpr double kSearchPitches = 0.3;
// Missing ticks stepped over before a walk ends.
constexpr int kMaxSkips = 2;

bool usable(std::span<const std::uint8_t> usable_columns, int x) {
  return usable_columns.empty() || (x >= 0 && static_cast<std::size_t>(x) < usable_columns.size() &&
                                    usable_columns[static_cast<std::size_t>(x)] != 0);
}

bool usable(const TickFinderOptions& o, int x) {
  return usable(o.usable, x);
}

struct Walker {
  std::span<const double> profile;
  std::span<const double> s;
  const TickFinderOptions& options;
  double threshold = 0.0;

  // The strongest local maximum of the sharpness within [lo, hi], or -1.
  [[nodiscard]] int peak_in(double lo, double hi) const {
    int best = -1;
    double best_value = threshold;
    const int a = std::max(static_cast<int>(std::ceil(lo)), options.columns.begin + 2);
    const int b = std::min(static_cast<int>(std::floor(hi)), options.columns.end - 3);
    for (int x = a; x <= b; ++x) {
      if (!usable(options, x)) continue;
      const auto i = static_cast<std::size_t>(x);
      if (s[i] > best_value && s[i] >= s[i - 1] && s[i] >= s[i + 1]) {
        best = x;
        best_value = s[i];
      }
    }
    return best;
  }

  // Fits the line model around column x; false if it does not look like a tick.
  bool fit(int x, double pitch, FoundTick& out) const {
    const int half = std::clamp(static_cast<int>(std::lround(0.4 * pitch)), 4, 12);
    const int begin = std::max(x - half, options.columns.begin);
    const int end = std::min(x + half + 1, options.columns.end);
    if (end - begin < 8) return false;
    std::array<std::uint8_t, 2 * 12 + 1> use{};
    for (int c = begin; c < end; ++c) use[static_cast<std::size_t>(c - begin)] = usable(options, c) ? 1 : 0;
    LineFitRequest request;
    request.profile = profile.subspan(static_cast<std::size_t>(begin), static_cast<std::size_t>(end - begin));
    request.use = std::span<const std::uint8_t>(use.data(), static_cast<std::size_t>(end - begin));
    request.first_column = begin;
    request.polarity = options.polarity;
    request.centre_guess_px = x;
    request.sigma_guess_px = 0.7;
    const LineFitResult f = fit_line_profile(request);
    if (!f.converged || !(f.contrast_dn > 0.0) || std::abs(f.params.centre_px - x) > 1.5 ||
        !(f.params.sigma_px > 0.2 && f.params.sigma_px < 0.3 * pitch)) {
      return false;
    }
    out.fit = f;
    return true;
  }

  // Walks from `start` (already fitted, label `label`) in direction `step` (+1/-1).
  int walk(const FoundTick& start, double pitch, int step, std::span<FoundTick> out) const {
    int n = 0;
    double position = start.fit.params.centre_px;
    double local_pitch = pitch;
    int label = start.label;
    int skips = 0;
    while (n < static_cast<int>(out.size())) {
      const double predicted = position + step * local_pitch * (skips + 1);
      if (predicted < options.columns.begin || predicted >= options.columns.end) break;
      const double reach = kSearchPitches * local_pitch;
      const int x = peak_in(predicted - reach, predicted + reach);
      FoundTick tick;
      if (x < 0 || !fit(x, local_pitch, tick)) {
        if (++skips > kMaxSkips) break;
        continue;
      }
      const int labels = skips + 1;
      const double spacing = std::abs(tick.fit.params.centre_px - position) / labels;
      // The pitch changes slowly across the image: follow it, but not one tick's error.
      local_pitch = 0.7 * local_pitch + 0.3 * spacing;
      position = tick.fit.params.centre_px;
      label += step * labels;
      tick.label = label;
      out[static_cast<std::size_t>(n++)] = tick;
      skips = 0;
    }
    return n;
  }
};

}  // namespace

void tick_sharpness(std::span<const double> p, PixelRange columns, Polarity polarity, std::span<double> s) {
  std::fill(s.begin(), s.end(), 0.0);
  const double sign = polarity == Polarity::dark ? 1.0 : -1.0;
  for (int x = std::max(columns.begin, 2); x < std::min(columns.end, static_cast<int>(p.size()) - 2); ++x) {
    const auto i = static_cast<std::size_t>(x);
    s[i] = sign * (0.5 * (p[i - 2] + p[i + 2]) - p[i]);
  }
}

int find_ticks(std::span<const double> profile, const TickFinderOptions& options, std::span<FoundTick> out,
               std::span<double> scratch) {
  if (profile.size() < 16 || scratch.size() < profile.size() || out.empty() || !(options.nominal_pitch_px >= 2.0)) {
    return 0;
  }
  tick_sharpness(profile, options.columns, options.polarity, scratch);
  double strongest = 0.0;
  for (int x = std::max(options.columns.begin, 0); x < std::min(options.columns.end, static_cast<int>(profile.size()));
       ++x) {
    if (usable(options, x)) strongest = std::max(strongest, scratch[static_cast<std::size_t>(x)]);
  }
  if (!(strongest > 0.0)) return 0;
  Walker walker{profile, scratch, options, kPeakShare * strongest};

  // The walk starts at the tick nearest the configured zero that fits as a tick: label by
  // label outwards, so that one tick the fit cannot take (JPEG ringing on a line sharper
  // than a pixel) is stepped over like any other, not the end of the scale. Its label
  // counts pitches from zero_px (the caller checks how far the zero tick is from it).
  const double pitch = options.nominal_pitch_px;
  FoundTick zero;
  bool started = false;
  for (int reach = 0; !started && reach < 40; ++reach) {
    for (const int k : {-reach, reach}) {
      const double centre = options.zero_hint_px + k * pitch;
      const int x = walker.peak_in(centre - 0.5 * pitch, centre + 0.5 * pitch);
      if (x >= 0 && walker.fit(x, pitch, zero)) {
        started = true;
        break;
      }
      if (reach == 0) break;
    }
  }
  if (!started) return 0;
  zero.label = static_cast<int>(std::lround((zero.fit.params.centre_px - options.zero_hint_px) / pitch));

  std::array<FoundTick, kMaxTicks> left{};
  std::array<FoundTick, kMaxTicks> right{};
  const int n_left = walker.walk(zero, pitch, -1, left);
  const int n_right = walker.walk(zero, pitch, +1, right);
  int n = 0;
  const auto capacity = static_cast<int>(out.size());
  for (int i = n_left - 1; i >= 0 && n < capacity; --i)
    out[static_cast<std::size_t>(n++)] = left[static_cast<std::size_t>(i)];
  if (n < capacity) out[static_cast<std::size_t>(n++)] = zero;
  for (int i = 0; i < n_right && n < capacity; ++i)
    out[static_cast<std::size_t>(n++)] = right[static_cast<std::size_t>(i)];
  return n;
}

PitchCheck check_pitch(std::span<const FoundTick> ticks, std::span<const double> sharpness,
                       std::span<const std::uint8_t> usable_columns) {
  // Each decided by a majority of at least four neighbour pairs, so that a speck of dust
  // or a tick under the pointer does not decide it.
  constexpr int kMinPairs = 4;
  constexpr double kBetweenShare = 0.5;  // an unlabelled line this sharp next to its neighbours is a tick
  constexpr double kMargin = 0.25;       // of the spacing, next to each tick (its own flanks, JPEG ringing)
  const auto n = static_cast<int>(sharpness.size());
  auto peak_near = [&](double centre) {
    double best = 0.0;
    const auto c = static_cast<int>(std::lround(centre));
    for (int x = std::max(c - 1, 0); x <= std::min(c + 1, n - 1); ++x)
      best = std::max(best, sharpness[static_cast<std::size_t>(x)]);
    return best;
  };
  int pairs = 0;
  int with_line_between = 0;
  int skipping = 0;
  for (std::size_t k = 1; k < ticks.size(); ++k) {
    const double a = ticks[k - 1].fit.params.centre_px;
    const double b = ticks[k].fit.params.centre_px;
    const int step = ticks[k].label - ticks[k - 1].label;
    ++pairs;
    skipping += step > 1 ? 1 : 0;
    if (step != 1) continue;
    const double margin = kMargin * (b - a);
    const double level = kBetweenShare * std::min(peak_near(a), peak_near(b));
    bool line = false;
    for (int x = std::max(static_cast<int>(std::ceil(a + margin)), 1);
         x <= std::min(static_cast<int>(std::floor(b - margin)), n - 2) && !line; ++x) {
      const auto i = static_cast<std::size_t>(x);
      line = usable(usable_columns, x) && sharpness[i] >= level && sharpness[i] >= sharpness[i - 1] &&
             sharpness[i] >= sharpness[i + 1];
    }
    with_line_between += line ? 1 : 0;
  }
  if (pairs < kMinPairs) return PitchCheck::consistent;
  if (2 * with_line_between > pairs) return PitchCheck::multiple;
  if (2 * skipping > pairs) return PitchCheck::fraction;
  return PitchCheck::consistent;
}

}  // namespace gyrod::core::readout
