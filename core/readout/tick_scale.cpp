#include "core/readout/tick_scale.hpp"

#include <algorithm>
#include <cmath>

namespace gyrod::core::readout {

namespace {

// A tick counts if its contrast reaches this share of the median tick's and its width
// lies within this factor of the median width (the eyepiece rim dims and cuts ticks).
constexpr double kMinContrastShare = 0.3;
constexpr double kWidthFactor = 2.0;
// Fewest ticks for a map (and for a shift in one frame).
constexpr int kMinTicks = 5;
// Gauss-Newton of the shift: iterations and the step below which it has converged.
constexpr int kShiftIterations = 5;
constexpr double kShiftConvergedPx = 1e-5;
// A frame whose comb fits its reference this much worse than usual (variance ratio)
// has moved further than the local search reaches: find the shift again.
constexpr double kJumpVarianceRatio = 16.0;
constexpr int kTickNoiseMemoryFrames = 50;
// The camera moved this far while the first frames were averaged: keep the first frame's reference.
constexpr double kRefineShiftLimitPx = 0.05;

bool usable_at(std::span<const std::uint8_t> usable, int x) {
  return usable.empty() ||
         (x >= 0 && static_cast<std::size_t>(x) < usable.size() && usable[static_cast<std::size_t>(x)] != 0);
}

double median_of(std::span<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::string_view name(TickScaleState state) {
  switch (state) {
    case TickScaleState::off:
      return "off";
    case TickScaleState::learning:
      return "learning";
    case TickScaleState::ready:
      return "ready";
    case TickScaleState::failed:
      return "failed";
  }
  return "off";
}

void TickScale::configure(const TickScaleSetup& setup, int width, int height) {
  setup_ = setup;
  width_ = width;
  height_ = height;
  const int rows = setup_.tick_rows.size();
  bands_ = rows >= 24 ? 3 : (rows >= 12 ? 2 : 1);
  for (int b = 0; b < bands_; ++b) {
    band_rows_[static_cast<std::size_t>(b)] = {setup_.tick_rows.begin + rows * b / bands_,
                                               setup_.tick_rows.begin + rows * (b + 1) / bands_};
  }
  const auto n = static_cast<std::size_t>(std::max(width, 0));
  for (int b = 0; b < kMaxBands; ++b) {
    band_sum_[static_cast<std::size_t>(b)].assign(b < bands_ ? n : 0, 0.0);
    band_mean_[static_cast<std::size_t>(b)].assign(b < bands_ ? n : 0, 0.0);
  }
  band_count_.assign(n, 0);
  full_mean_.assign(n, 0.0);
  reference_usable_.assign(n, 0);
  scratch_.assign(n, 0.0);
  reference_sharpness_.assign(n, 0.0);
  sharpness_.assign(n, 0.0);
  band_profile_.reserve(width);
  reset();
}

void TickScale::reset() {
  shift_valid_ = false;
  shift_px_ = 0.0;
  shift_offset_px_ = 0.0;
  shift_sigma_px_ = kNaN;
  gain_ = 1.0;
  noise_variance_dn2_ = 0.0;
  noise_frames_ = 0;
  residual_rms_dn_ = kNaN;
  ticks_in_shift_ = 0;
  tick_count_ = 0;
  fit_ = TickGeometryFit{};
  zero_offset_px_ = kNaN;
  pitch_ratio_ = kNaN;
  frames_learned_ = 0;
  learned_shift_sum_px_ = 0.0;
  refining_ = false;
  labelling_contradicted_ = false;
  for (auto& s : band_sum_) std::fill(s.begin(), s.end(), 0.0);
  std::fill(band_count_.begin(), band_count_.end(), 0);
  const bool rows_ok =
      !setup_.tick_rows.empty() && setup_.tick_rows.begin >= 0 && setup_.tick_rows.end <= height_ && width_ >= 32;
  if (width_ == 0) {
    state_ = TickScaleState::off;
    reason_ = "the ticks are not watched";
  } else if (setup_.tick_rows.empty()) {
    state_ = TickScaleState::failed;
    reason_ =
        "no ticks found in the measurement's first frame: the linear scale is used (set scale.tick_rows to rows "
        "where every tick shows)";
  } else if (!rows_ok) {
    state_ = TickScaleState::failed;
    reason_ = "the tick rows lie outside the frame";
  } else {
    state_ = TickScaleState::learning;
    reason_ = "waiting for the first frame";
  }
}

std::string_view TickScale::reason() const {
  if (ready()) return {};
  if (state_ == TickScaleState::ready) return "the ticks do not match their reference in this frame";
  return reason_;
}

void TickScale::update(const cv::Mat& frame, std::span<const std::uint8_t> usable) {
  switch (state_) {
    case TickScaleState::learning:
      learn(frame, usable);
      build_reference();  // from this first frame: readings start at once
      refining_ = state_ == TickScaleState::ready && setup_.reference_frames > 1;
      return;
    case TickScaleState::ready:
      track(frame, usable);
      if (refining_) {
        // The refined reference averages frames of one camera position only.
        if (!shift_valid_ || std::abs(shift_px_) > kRefineShiftLimitPx) {
          refining_ = false;
          return;
        }
        learn(frame, usable);
        learned_shift_sum_px_ += shift_px_;  // against the first frame, which has 0
        if (frames_learned_ >= setup_.reference_frames) {
          refining_ = false;
          const double shift = shift_px_;
          const double sigma = shift_sigma_px_;
          // The averaged ticks sit at the mean shift of the frames averaged, not at the
          // first frame's (a drifting camera moves them while they are averaged).
          const double reference_shift = learned_shift_sum_px_ / frames_learned_;
          saved_ticks_ = ticks_;
          const int saved_count = tick_count_;
          const TickGeometryFit saved_fit = fit_;
          build_reference();
          const bool refined = state_ == TickScaleState::ready;
          if (!refined && !labelling_contradicted_) {  // keep the first frame's reference
            ticks_ = saved_ticks_;
            tick_count_ = saved_count;
            fit_ = saved_fit;
            state_ = TickScaleState::ready;
            tick_sharpness(full_mean_, {0, width_}, setup_.polarity, reference_sharpness_);
          }
          // Continuity: shift_px() and the readings held through the first frame's map
          // stay referred to the first frame. Without it, a camera drifting 0.008 px/s put
          // those held readings 3e-4 incr off, and an early tape-zero fit, which leans on
          // its first samples, 5 sigma off.
          const double offset = refined ? reference_shift : 0.0;
          shift_offset_px_ += offset;
          shift_px_ = shift - offset;
          shift_sigma_px_ = sigma;
          shift_valid_ = true;
        }
      }
      return;
    case TickScaleState::off:
    case TickScaleState::failed:
      return;
  }
}

void TickScale::learn(const cv::Mat& frame, std::span<const std::uint8_t> usable) {
  for (int b = 0; b < bands_; ++b) {
    band_profile_.compute(frame, band_rows_[static_cast<std::size_t>(b)], {0, width_});
    const auto& mean = band_profile_.mean();
    auto& sum = band_sum_[static_cast<std::size_t>(b)];
    for (int x = 0; x < width_; ++x) {
      if (usable_at(usable, x)) sum[static_cast<std::size_t>(x)] += mean[static_cast<std::size_t>(x)];
    }
  }
  for (int x = 0; x < width_; ++x) {
    if (usable_at(usable, x)) ++band_count_[static_cast<std::size_t>(x)];
  }
  ++frames_learned_;
}

bool TickScale::fit_band(std::span<const double> profile, const LineParams& seed, int begin, int count,
                         LineFitResult& out) const {
  std::array<std::uint8_t, kMaxWindow> use{};
  for (int i = 0; i < count; ++i) {
    use[static_cast<std::size_t>(i)] = reference_usable_[static_cast<std::size_t>(begin + i)];
  }
  LineFitRequest request;
  request.profile = profile.subspan(static_cast<std::size_t>(begin), static_cast<std::size_t>(count));
  request.use = std::span<const std::uint8_t>(use.data(), static_cast<std::size_t>(count));
  request.first_column = begin;
  request.polarity = setup_.polarity;
  request.centre_guess_px = seed.centre_px;
  request.sigma_guess_px = seed.sigma_px;
  out = fit_line_profile(request);
  return out.converged && out.contrast_dn > 0.0 && std::abs(out.params.centre_px - seed.centre_px) < 1.0;
}

void TickScale::build_reference() {
  const int min_count = std::max(1, frames_learned_ / 2);
  const int total_rows = setup_.tick_rows.size();
  for (int x = 0; x < width_; ++x) {
    const auto i = static_cast<std::size_t>(x);
    const int count = band_count_[i];
    reference_usable_[i] = count >= min_count ? 1 : 0;
    double full = 0.0;
    for (int b = 0; b < bands_; ++b) {
      const auto bi = static_cast<std::size_t>(b);
      band_mean_[bi][i] = count > 0 ? band_sum_[bi][i] / count : 0.0;
      full += band_mean_[bi][i] * band_rows_[bi].size();
    }
    full_mean_[i] = full / total_rows;
  }

  // 1. The ticks, numbered from the one nearest the configured zero.
  TickFinderOptions options;
  options.nominal_pitch_px = setup_.scale.px_per_incr;
  options.zero_hint_px = setup_.scale.zero_px;
  options.polarity = setup_.polarity;
  options.columns = {0, width_};
  options.usable = reference_usable_;
  const int found = find_ticks(full_mean_, options, found_, scratch_);
  if (found < kMinTicks) {
    state_ = TickScaleState::failed;
    reason_ = "fewer than 5 ticks in the tick rows (set scale.tick_rows to rows that show every tick)";
    return;
  }
  // The labelling against the comb: a pitch that numbers every second tick (or every
  // tick twice) gives a map as smooth as the right one, on the wrong scale.
  switch (check_pitch(std::span<const FoundTick>(found_.data(), static_cast<std::size_t>(found)), scratch_,
                      reference_usable_)) {
    case PitchCheck::consistent:
      break;
    case PitchCheck::multiple:
      state_ = TickScaleState::failed;
      labelling_contradicted_ = true;
      reason_ =
          "the tick rows show a tick between every two that scale.px_per_incr spaces: the configured pitch is a "
          "multiple of the display's; no reading until [scale] is corrected (gyroctl calibrate-scale)";
      return;
    case PitchCheck::fraction:
      state_ = TickScaleState::failed;
      labelling_contradicted_ = true;
      reason_ =
          "the ticks are further apart than scale.px_per_incr says (most steps skip a tick): the configured pitch "
          "is a fraction of the display's; no reading until [scale] is corrected (gyroctl calibrate-scale)";
      return;
  }

  // 2. The ones that look like the others (the eyepiece rim dims and cuts ticks).
  std::array<double, kMaxTicks> contrasts{};
  std::array<double, kMaxTicks> widths{};
  for (int t = 0; t < found; ++t) {
    contrasts[static_cast<std::size_t>(t)] = found_[static_cast<std::size_t>(t)].fit.contrast_dn;
    widths[static_cast<std::size_t>(t)] = found_[static_cast<std::size_t>(t)].fit.params.sigma_px;
  }
  const double contrast_median = median_of(std::span<double>(contrasts.data(), static_cast<std::size_t>(found)));
  const double width_median = median_of(std::span<double>(widths.data(), static_cast<std::size_t>(found)));
  tick_count_ = 0;
  int observations = 0;
  for (int t = 0; t < found && tick_count_ < kMaxTicks; ++t) {
    const FoundTick& f = found_[static_cast<std::size_t>(t)];
    const LineParams& p = f.fit.params;
    if (f.fit.contrast_dn < kMinContrastShare * contrast_median || p.sigma_px > kWidthFactor * width_median ||
        p.sigma_px < width_median / kWidthFactor) {
      continue;
    }
    const int half = std::clamp(static_cast<int>(std::ceil(3.0 * p.sigma_px)) + 2, 3, (kMaxWindow - 1) / 2);
    const auto centre = static_cast<int>(std::lround(p.centre_px));
    if (centre - half < 0 || centre + half + 1 > width_) continue;
    TrackedTick& tick = ticks_[static_cast<std::size_t>(tick_count_++)];
    tick.label = f.label;
    tick.params = p;
    tick.x_ref = f.fit.x_ref;
    tick.begin = centre - half;
    tick.count = 2 * half + 1;

    TickObservation& mean = observations_[static_cast<std::size_t>(observations++)];
    mean = TickObservation{};
    mean.kind = TickObservation::Kind::mean;
    mean.label = f.label;
    mean.rows = setup_.tick_rows;
    mean.value_px = p.centre_px;
    mean.sigma_px = std::max(f.fit.centre_sd_px, 1e-4);
    // 3. How each tick leans: its centre in the lower bands against the top band.
    if (bands_ > 1) {
      std::array<LineFitResult, kMaxBands> band_fit{};
      bool all = true;
      for (int b = 0; b < bands_ && all; ++b) {
        all = fit_band(band_mean_[static_cast<std::size_t>(b)], p, tick.begin, tick.count,
                       band_fit[static_cast<std::size_t>(b)]);
      }
      // One tilt per tick, the bottom band against the top: two tilts against the same top
      // band share its error, and taking them as independent overstates the roll.
      if (all) {
        const LineFitResult& top = band_fit[0];
        const LineFitResult& bottom = band_fit[static_cast<std::size_t>(bands_ - 1)];
        TickObservation& tilt = observations_[static_cast<std::size_t>(observations++)];
        tilt = TickObservation{};
        tilt.kind = TickObservation::Kind::tilt;
        tilt.label = f.label;
        tilt.rows = band_rows_[static_cast<std::size_t>(bands_ - 1)];
        tilt.rows_b = band_rows_[0];
        tilt.value_px = bottom.params.centre_px - top.params.centre_px;
        tilt.sigma_px = std::max(std::hypot(bottom.centre_sd_px, top.centre_sd_px), 1e-4);
      }
    }
  }
  if (tick_count_ < kMinTicks) {
    state_ = TickScaleState::failed;
    reason_ = "fewer than 5 clear ticks in the tick rows (set scale.tick_rows to rows that show every tick)";
    return;
  }

  // 4. The smooth map through them.
  TickGeometryPriors priors;
  priors.width_px = width_;
  priors.height_px = height_;
  priors.y_ref_px = 0.5 * (setup_.tick_rows.begin + setup_.tick_rows.end - 1);
  priors.pitch_px = setup_.scale.px_per_incr;
  priors.x0_px = setup_.scale.zero_px;
  for (int t = 0; t < tick_count_; ++t) {
    if (ticks_[static_cast<std::size_t>(t)].label == 0)
      priors.x0_px = ticks_[static_cast<std::size_t>(t)].params.centre_px;
  }
  fit_ = fit_tick_geometry(std::span<TickObservation>(observations_.data(), static_cast<std::size_t>(observations)),
                           priors);
  if (!fit_.ok) {
    state_ = TickScaleState::failed;
    reason_ = "the ticks do not fit a smooth scale (check scale.px_per_incr and scale.tick_rows)";
    return;
  }
  first_label_ = ticks_[0].label;
  last_label_ = ticks_[0].label;
  for (int t = 0; t < tick_count_; ++t) {
    TrackedTick& tick = ticks_[static_cast<std::size_t>(t)];
    tick.gain = fit_.geometry.shift_gain(tick.label, setup_.tick_rows);
    first_label_ = std::min(first_label_, tick.label);
    last_label_ = std::max(last_label_, tick.label);
  }
  misfit_count_ = 0;
  for (int o = 0; o < observations && misfit_count_ < kMaxTicks; ++o) {
    const TickObservation& ob = observations_[static_cast<std::size_t>(o)];
    if (ob.kind != TickObservation::Kind::mean || !ob.used) continue;
    const double pitch = fit_.geometry.local_pitch_px(ob.label, ob.rows);
    if (!(std::abs(pitch) > 0.0)) continue;
    misfit_label_[static_cast<std::size_t>(misfit_count_)] = ob.label;
    misfit_incr_[static_cast<std::size_t>(misfit_count_++)] =
        (ob.value_px - fit_.geometry.band_column(ob.label, ob.rows)) / pitch;
  }
  // Only the smooth part is the model's error: a graduation error moves one tick, not the
  // display's lines, and white scatter is the covariance's (Birge-scaled) business. So
  // the residuals averaged over neighbouring ticks, with the white scatter's expected share
  // of that average (from the residuals' first differences) removed in quadrature.
  if (misfit_count_ >= 3) {
    constexpr int kHalfWindow = 4;
    double diff2 = 0.0;
    for (int k = 1; k < misfit_count_; ++k) {
      const double d = misfit_incr_[static_cast<std::size_t>(k)] - misfit_incr_[static_cast<std::size_t>(k - 1)];
      diff2 += d * d;
    }
    const double white_var = 0.5 * diff2 / (misfit_count_ - 1);
    std::array<double, kMaxTicks> smooth{};
    double smooth2 = 0.0;
    double expected2 = 0.0;
    for (int k = 0; k < misfit_count_; ++k) {
      const int a = std::max(0, k - kHalfWindow);
      const int b = std::min(misfit_count_ - 1, k + kHalfWindow);
      double sum = 0.0;
      for (int i = a; i <= b; ++i) sum += misfit_incr_[static_cast<std::size_t>(i)];
      smooth[static_cast<std::size_t>(k)] = sum / (b - a + 1);
      smooth2 += smooth[static_cast<std::size_t>(k)] * smooth[static_cast<std::size_t>(k)];
      expected2 += white_var / (b - a + 1);
    }
    const double keep = smooth2 > 0.0 ? std::sqrt(std::max(0.0, 1.0 - expected2 / smooth2)) : 0.0;
    for (int k = 0; k < misfit_count_; ++k) {
      misfit_incr_[static_cast<std::size_t>(k)] = keep * smooth[static_cast<std::size_t>(k)];
    }
  }
  ++map_generation_;
  zero_offset_px_ = setup_.scale.zero_px - fit_.geometry.band_column(0.0, setup_.tick_rows);
  pitch_ratio_ = fit_.geometry.local_pitch_px(0.0, setup_.tick_rows) / setup_.scale.px_per_incr;
  tick_sharpness(full_mean_, {0, width_}, setup_.polarity, reference_sharpness_);
  state_ = TickScaleState::ready;
  reason_ = {};
  // The reference frame(s) define zero shift.
  shift_px_ = 0.0;
  gain_ = 1.0;
  shift_sigma_px_ = 0.0;
  shift_valid_ = true;
}

bool TickScale::gauss_newton(std::span<const std::uint8_t> usable, double& shift, double& gain, double& rss,
                             int& columns, double& shift_variance_unit) {
  const auto& profile = band_profile_.mean();
  std::array<double, kMaxWindow> values{};
  std::array<std::array<double, LineParams::kCount>, kMaxWindow> jacobian{};
  const bool dark = setup_.polarity == Polarity::dark;
  for (int it = 0; it < kShiftIterations; ++it) {
    double h00 = 0.0;
    double h01 = 0.0;
    double h11 = 0.0;
    double b0 = 0.0;
    double b1 = 0.0;
    rss = 0.0;
    columns = 0;
    ticks_in_shift_ = 0;
    for (int t = 0; t < tick_count_; ++t) {
      const TrackedTick& tick = ticks_[static_cast<std::size_t>(t)];
      const double d = tick.gain * shift;
      const int begin = tick.begin + static_cast<int>(std::lround(d));
      if (begin < 0 || begin + tick.count > width_) continue;
      bool free = true;
      for (int i = 0; i < tick.count && free; ++i) free = usable_at(usable, begin + i);
      if (!free) continue;  // the pointer is on it
      LineParams p = tick.params;
      p.centre_px += d;
      const double x_ref = tick.x_ref + d;
      evaluate_line_model(
          p, setup_.polarity, x_ref, begin, tick.count, {},
          std::span<double>(values.data(), static_cast<std::size_t>(tick.count)),
          std::span<std::array<double, LineParams::kCount>>(jacobian.data(), static_cast<std::size_t>(tick.count)));
      ++ticks_in_shift_;
      for (int i = 0; i < tick.count; ++i) {
        const auto ii = static_cast<std::size_t>(i);
        const int x = begin + i;
        const double m = values[ii];
        const double ground = p.ground + p.slope * (x - x_ref);
        // The whole local model moves with the shift: d m / d shift = -d m / d x.
        const double dm_dd = jacobian[ii][kIndexCentre] - (dark ? p.slope * m / ground : p.slope);
        const double j0 = m;
        const double j1 = gain * tick.gain * dm_dd;
        const double r = profile[static_cast<std::size_t>(x)] - gain * m;
        h00 += j0 * j0;
        h01 += j0 * j1;
        h11 += j1 * j1;
        b0 += j0 * r;
        b1 += j1 * r;
        rss += r * r;
        ++columns;
      }
    }
    if (ticks_in_shift_ < kMinTicks) return false;
    const double det = h00 * h11 - h01 * h01;
    if (!(det > 0.0) || !std::isfinite(det)) return false;
    const double dg = (h11 * b0 - h01 * b1) / det;
    const double ds = (h00 * b1 - h01 * b0) / det;
    shift_variance_unit = h00 / det;
    gain += dg;
    shift += ds;
    if (!std::isfinite(shift) || !std::isfinite(gain)) return false;
    if (std::abs(ds) < kShiftConvergedPx) break;
  }
  return true;
}

double TickScale::correlate_jump(std::span<const std::uint8_t> usable) {
  const int first = ticks_[0].begin;
  const int last =
      ticks_[static_cast<std::size_t>(tick_count_ - 1)].begin + ticks_[static_cast<std::size_t>(tick_count_ - 1)].count;
  tick_sharpness(band_profile_.mean(), {0, width_}, setup_.polarity, sharpness_);
  const auto centre = static_cast<int>(std::lround(shift_px_));
  const int reach = static_cast<int>(std::ceil(0.5 * setup_.scale.px_per_incr));
  double best = -1.0;
  int best_lag = centre;
  for (int lag = centre - reach; lag <= centre + reach; ++lag) {
    double c = 0.0;
    for (int x = std::max(first, 0); x < std::min(last, width_); ++x) {
      const int xs = x + lag;
      if (xs < 0 || xs >= width_ || !usable_at(usable, xs)) continue;
      c += reference_sharpness_[static_cast<std::size_t>(x)] * sharpness_[static_cast<std::size_t>(xs)];
    }
    if (c > best) {
      best = c;
      best_lag = lag;
    }
  }
  return best_lag;
}

void TickScale::track(const cv::Mat& frame, std::span<const std::uint8_t> usable) {
  // The whole width: a shift of any size keeps every tick's columns computed.
  band_profile_.compute(frame, setup_.tick_rows, {0, width_});
  double shift = shift_px_;
  double gain = gain_;
  double rss = 0.0;
  int columns = 0;
  double unit = 0.0;
  bool ok = gauss_newton(usable, shift, gain, rss, columns, unit);
  double variance = ok && columns > 2 ? rss / (columns - 2) : kNaN;
  const bool settled = noise_frames_ >= 5;
  if (!ok || (settled && variance > kJumpVarianceRatio * noise_variance_dn2_)) {
    // Moved further than the local search reaches (a knock): find it again.
    shift = correlate_jump(usable);
    gain = gain_;
    ok = gauss_newton(usable, shift, gain, rss, columns, unit);
    variance = ok && columns > 2 ? rss / (columns - 2) : kNaN;
    if (!ok || (settled && variance > kJumpVarianceRatio * noise_variance_dn2_)) {
      shift_valid_ = false;
      residual_rms_dn_ = std::isfinite(variance) ? std::sqrt(variance) : kNaN;
      return;
    }
  }
  noise_frames_ = std::min(noise_frames_ + 1, kTickNoiseMemoryFrames);
  noise_variance_dn2_ += (variance - noise_variance_dn2_) / noise_frames_;
  shift_px_ = shift;
  gain_ = gain;
  shift_sigma_px_ = std::sqrt(std::max(unit, 0.0) * std::max(noise_variance_dn2_, variance));
  residual_rms_dn_ = std::sqrt(variance);
  shift_valid_ = true;
}

double TickScale::label_at(double x_px) const {
  if (!ready()) return kNaN;
  return fit_.geometry.label_at(x_px, setup_.pointer_rows, shift_px_);
}

double TickScale::label_at(double x_px, double shift_px) const {
  if (!ready() || !std::isfinite(shift_px)) return kNaN;
  return fit_.geometry.label_at(x_px, setup_.pointer_rows, shift_px - shift_offset_px_);
}

double TickScale::local_pitch_px(double j) const {
  if (state_ != TickScaleState::ready) return kNaN;
  return fit_.geometry.local_pitch_px(j, setup_.pointer_rows);
}

double TickScale::shift_gain(double j) const {
  if (state_ != TickScaleState::ready) return kNaN;
  return fit_.geometry.shift_gain(j, setup_.pointer_rows);
}

double TickScale::map_sigma_incr(double j) const {
  if (state_ != TickScaleState::ready) return kNaN;
  return label_sigma(fit_, j, setup_.pointer_rows);
}

double TickScale::map_misfit_incr(double j) const {
  if (state_ != TickScaleState::ready || misfit_count_ == 0 || !std::isfinite(j)) return 0.0;
  // The nearest used tick on each side (labels ascend with the column), linearly between.
  int below = -1;
  int above = -1;
  for (int k = 0; k < misfit_count_; ++k) {
    const int label = misfit_label_[static_cast<std::size_t>(k)];
    if (label <= j && (below < 0 || label > misfit_label_[static_cast<std::size_t>(below)])) below = k;
    if (label >= j && (above < 0 || label < misfit_label_[static_cast<std::size_t>(above)])) above = k;
  }
  if (below < 0) return misfit_incr_[static_cast<std::size_t>(above)];
  if (above < 0) return misfit_incr_[static_cast<std::size_t>(below)];
  const double jb = misfit_label_[static_cast<std::size_t>(below)];
  const double ja = misfit_label_[static_cast<std::size_t>(above)];
  const double eb = misfit_incr_[static_cast<std::size_t>(below)];
  const double ea = misfit_incr_[static_cast<std::size_t>(above)];
  return ja > jb ? eb + (ea - eb) * (j - jb) / (ja - jb) : eb;
}

int TickScale::map_error_modes(double j, std::span<double> out) const {
  if (state_ != TickScaleState::ready) return 0;
  return label_error_modes(fit_, j, setup_.pointer_rows, out);
}

}  // namespace gyrod::core::readout
