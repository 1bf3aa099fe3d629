#include "core/readout/pointer_readout.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/readout/scale_calibration.hpp"

namespace gyrod::core::readout {

namespace {

// Share of the band's pixels clipped at 255 above which the whole frame counts as saturated.
constexpr double kFrameSaturatedFraction = 0.5;
// A second line with at least this share of the best one's contrast makes acquisition ambiguous.
constexpr double kAmbiguousAmplitudeRatio = 0.6;
// Learning rate of the pointer width from good fits.
constexpr double kWidthLearningRate = 0.2;
// The camera moved this far since the background was learned: learn it again.
constexpr double kBackgroundShiftTolerancePx = 0.1;
// Pooled noise: memory in frames; a frame whose own residual variance exceeds the
// pooled one by this factor uses its own.
constexpr int kNoiseMemoryFrames = 50;
// Fewest tick-free rows worth a cold-start profile of their own.
constexpr int kMinTickFreeRows = 8;
constexpr double kNoiseOutlierFactor = 9.0;

PixelRange intersect(PixelRange a, PixelRange b) {
  return {std::max(a.begin, b.begin), std::min(a.end, b.end)};
}

bool covers(PixelRange outer, PixelRange inner) {
  return inner.begin >= outer.begin && inner.end <= outer.end;
}

}  // namespace

PointerReadout::PointerReadout(const ReadoutConfig& config) : config_(config) {
  validate(config_);
  configured_pointer_rows_ = config_.pointer_rows;
  sigma_px_ = config_.tuning.pointer_sigma_px;
  search_.set_template(sigma_px_);
}

double PointerReadout::current_shift_px() const {
  const double s = tick_scale_.shift_px();
  return std::isfinite(s) ? s : 0.0;
}

bool PointerReadout::ticks_convert() const {
  const TickScaleState s = tick_scale_.state();
  return config_.scale.mode == ScaleMode::ticks && (s == TickScaleState::learning || s == TickScaleState::ready);
}

double PointerReadout::reconverted_incr(double position_px, double camera_shift_px) const {
  if (!ticks_convert()) return PointerReading::kNaN;
  return config_.scale.sign * tick_scale_.label_at(position_px, camera_shift_px);
}

double PointerReadout::scale_sigma_incr(double position_incr) const {
  if (!ticks_convert()) return 0.0;
  if (!tick_scale_.ready() || !std::isfinite(position_incr)) return PointerReading::kNaN;
  return tick_scale_.map_sigma_incr(config_.scale.sign * position_incr);
}

fit::SystematicField PointerReadout::scale_error_field() const {
  if (!ticks_convert() || !tick_scale_.ready()) return {};
  const double j_lo = tick_scale_.first_label();
  const double j_hi = tick_scale_.last_label();
  if (!(j_hi > j_lo)) return {};
  const int nodes = std::clamp(static_cast<int>(j_hi - j_lo) + 1, 2, fit::SystematicField::kMaxNodes);
  const double sign = config_.scale.sign;
  // u = sign j: the grid runs up in u whatever the sign.
  const double u_begin = std::min(sign * j_lo, sign * j_hi);
  const double step = (j_hi - j_lo) / (nodes - 1);
  std::array<double, fit::SystematicField::kMaxModes> e{};
  const std::span<double> parameter_modes(e.data(), e.size() - 1);  // the last one: the misfit
  const int modes = tick_scale_.map_error_modes(sign * u_begin, parameter_modes);
  if (modes <= 0) return {};
  // The parameters' modes, and the map's misfit at the ticks as one more: the model's own
  // error that its covariance does not hold (the ticks' residual pattern, carried over to
  // the pointer rows as it is).
  fit::SystematicField field(u_begin, step, nodes, modes + 1);
  for (int k = 0; k < nodes; ++k) {
    const double u = field.node_incr(k);
    if (tick_scale_.map_error_modes(sign * u, parameter_modes) != modes) return {};
    for (int m = 0; m < modes; ++m) field.set_value(m, k, sign * e[static_cast<std::size_t>(m)]);
    field.set_value(modes, k, sign * tick_scale_.map_misfit_incr(sign * u));
  }
  return field;
}

void PointerReadout::reset() {
  config_.pointer_rows = configured_pointer_rows_;
  pointer_rows_checked_ = false;
  tracking_ = false;
  width_ = 0;
  height_ = 0;
  sigma_px_ = config_.tuning.pointer_sigma_px;
  search_.set_template(sigma_px_);
  masking_active_ = false;
  mask_shift_px_ = 0.0;
  frames_ = 0;
  noise_variance_.fill(0.0);
  noise_frames_.fill(0);
  temporal_variance_ = 0.0;
  temporal_frames_ = 0;
  free_rows_ = {};
  tick_rows_ = {};
  tick_scale_ = TickScale{};
  forget_background();
}

void PointerReadout::forget_background() {
  background_.forget();
  background_shift_px_ = current_shift_px();
}

int PointerReadout::background_exclusion_px() const {
  // The pointer's tails: at 5 sigma the line is 4e-6 of its depth. (JPEG blocks it
  // shares would call for 8 px more; the benchmark shows no gain from it.)
  return static_cast<int>(std::ceil(5.0 * sigma_px_)) + 2;
}

bool PointerReadout::learning_background() const {
  return config_.tuning.learn_background && config_.polarity == Polarity::dark;
}

void PointerReadout::learn_background(double pointer_px) {
  if (!learning_background()) {
    return;
  }
  const double variance = background_.learn(profile_, intersect(computed_, valid_),
                                            static_cast<int>(std::lround(pointer_px)), background_exclusion_px());
  if (std::isfinite(variance)) {
    temporal_frames_ = std::min(temporal_frames_ + 1, kNoiseMemoryFrames);
    temporal_variance_ += (variance - temporal_variance_) / temporal_frames_;
  }
}

double PointerReadout::noise_variance_for(FitGround ground, double residual_variance) const {
  const auto g = static_cast<std::size_t>(ground);
  // Best: the temporal scatter of the learned background over the same rows (JPEG's
  // static artefacts inflate fit residuals without moving the line). Else the pooled
  // residual variance of recent fits; else this fit's own.
  double pooled = residual_variance;
  if (temporal_frames_ >= 5) {
    // Fewer rows averaged: the variance grows as 1 / rows (independent pixel noise).
    const double rows_ratio = ground == FitGround::tick_free_rows
                                  ? static_cast<double>(config_.pointer_rows.size()) / free_rows_.size()
                                  : 1.0;
    pooled = temporal_variance_ * rows_ratio;
  } else if (noise_frames_[g] >= 5) {
    pooled = noise_variance_[g];
  }
  // A frame that fits far worse than the noise explains keeps its own residuals.
  return residual_variance > kNoiseOutlierFactor * pooled ? residual_variance : pooled;
}

void PointerReadout::update_noise(FitGround ground, const LineFitResult& fit) {
  const auto g = static_cast<std::size_t>(ground);
  noise_frames_[g] = std::min(noise_frames_[g] + 1, kNoiseMemoryFrames);
  noise_variance_[g] += (fit.residual_variance - noise_variance_[g]) / noise_frames_[g];
}

int PointerReadout::fit_half_width() const {
  // +-(4 sigma + 2): the tails carry the ground, and beyond 4 sigma the line adds no
  // information on its centre (line_position_bound.hpp shows the bound flat by then).
  return std::clamp(static_cast<int>(std::ceil(4.0 * sigma_px_)) + 2, 6, (kMaxFitColumns - 1) / 2);
}

void PointerReadout::warm_up(int width, int height) {
  width_ = width;
  height_ = height;
  valid_ = config_.pointer_columns.empty() ? PixelRange{0, width} : intersect(config_.pointer_columns, {0, width});
  const auto n = static_cast<std::size_t>(width);
  profile_.reserve(width);
  base_use_.assign(n, 0);
  std::fill(base_use_.begin() + valid_.begin, base_use_.begin() + valid_.end, static_cast<std::uint8_t>(1));
  use_ = base_use_;
  window_use_.assign(static_cast<std::size_t>(kMaxFitColumns), 0);
  window_shape_.assign(static_cast<std::size_t>(kMaxFitColumns), 1.0);
  free_profile_.reserve(width);
  row_scratch_.assign(n, 0.0);
  background_.reserve(width);
  comb_.configure(config_.scale.px_per_incr, width);
  tick_usable_.assign(n, 1);
}

void PointerReadout::resolve_tick_rows(const cv::Mat& frame) {
  if (config_.scale.mode == ScaleMode::linear && !config_.shift.enabled) return;
  tick_rows_ = config_.shift.tick_rows;
  if (tick_rows_.empty()) {
    // The rows where every tick shows, found in the measurement's first frame (the
    // pointer rows themselves if they show the ticks).
    try {
      tick_rows_ = find_tick_rows(frame, 0.6 * config_.scale.px_per_incr, 1.6 * config_.scale.px_per_incr);
      // A comb of any pitch: if [scale]'s pitch is a fraction of the display's, the
      // ticks still show, and the tick scale says so rather than reading through it.
      if (tick_rows_.empty()) tick_rows_ = find_tick_rows(frame, 4.0, 0.0);
    } catch (const InputError&) {
      tick_rows_ = {};  // a frame too small to search: no ticks, the scale stays linear
    }
  }
  TickScaleSetup setup;
  setup.scale = config_.scale;
  setup.tick_rows = tick_rows_;
  setup.pointer_rows = config_.pointer_rows;
  setup.polarity = config_.polarity;
  setup.reference_frames = config_.shift.reference_frames;
  tick_scale_.configure(setup, width_, height_);
}

bool PointerReadout::check_frame(const cv::Mat& frame, PointerReading& out) {
  if (frame.empty() || frame.data == nullptr) {
    out.status = ReadoutStatus::empty_frame;
    return false;
  }
  if (frame.type() != CV_8UC1 || frame.dims != 2) {
    out.status = ReadoutStatus::wrong_type;
    return false;
  }
  if (width_ == 0) {
    const bool size_ok = (config_.image_width_px == 0 || frame.cols == config_.image_width_px) &&
                         (config_.image_height_px == 0 || frame.rows == config_.image_height_px) && frame.cols >= 32 &&
                         config_.pointer_rows.end <= frame.rows && config_.pointer_columns.end <= frame.cols &&
                         config_.shift.tick_rows.end <= frame.rows;
    if (!size_ok) {
      out.status = ReadoutStatus::wrong_size;
      return false;
    }
    warm_up(frame.cols, frame.rows);
    resolve_tick_rows(frame);
  } else if (frame.cols != width_ || frame.rows != height_) {
    out.status = ReadoutStatus::wrong_size;
    return false;
  }
  return true;
}

PointerReading PointerReadout::process(const cv::Mat& frame) {
  PointerReading out;
  process(frame, out);
  return out;
}

void PointerReadout::process(const cv::Mat& frame, PointerReading& out) {
  out = PointerReading{};
  if (!check_frame(frame, out)) {
    return;  // says nothing about the pointer: tracking state stays
  }
  ++frames_;
  bool done = false;
  if (tracking_) {
    done = track(frame, out);
  }
  if (!done) {
    const bool was_tracking = tracking_;
    out = PointerReading{};
    acquire(frame, out);
    out.mode = was_tracking ? ReadoutMode::reacquired : ReadoutMode::acquired;
  }
  if (out.ok() && !pointer_rows_checked_) {
    pointer_rows_checked_ = true;
    if (fit_pointer_rows_to_pointer(frame, out.position_px)) {
      tick_scale_.set_pointer_rows(config_.pointer_rows);
      out = PointerReading{};
      acquire(frame, out);
      out.mode = ReadoutMode::acquired;
    }
  }
  if (out.ok()) {
    learn_width(out.width_px);
    learn_background(out.position_px);
    last_px_ = out.position_px;
    tracking_ = true;
  } else {
    tracking_ = false;
  }
  update_ticks(frame, out);
  if (out.ok()) {
    convert(out);
  }
}

void PointerReadout::convert(PointerReading& out) const {
  if (config_.scale.mode == ScaleMode::ticks && tick_scale_.labelling_contradicted()) {
    // The ticks contradict [scale]'s pitch: the linear scale from it would be as wrong.
    out.scale_mode = ScaleMode::ticks;
    out.status = ReadoutStatus::no_scale;
    out.candidate_px = out.position_px;
    out.position_px = out.position_incr = out.sigma_px = out.sigma_incr = PointerReading::kNaN;
    return;
  }
  if (!ticks_convert()) {
    // The fixed linear scale (NOTES.md, section 3.1), optionally moved with the ticks.
    out.scale_mode = ScaleMode::linear;
    double x = out.position_px;
    if (config_.shift.compensate && std::isfinite(out.camera_shift_px)) {
      x -= out.camera_shift_px;
      out.shift_compensated = true;
    }
    out.position_incr = config_.scale.to_incr(x);
    out.sigma_incr = out.sigma_px / config_.scale.px_per_incr;
    out.scale_sigma_incr = 0.0;
    return;
  }
  out.scale_mode = ScaleMode::ticks;
  const double j = tick_scale_.label_at(out.position_px);
  const double pitch = tick_scale_.local_pitch_px(j);
  if (!std::isfinite(j) || !(std::abs(pitch) > 0.0)) {
    // The pointer was found, but this frame's ticks cannot place it (learning, or they
    // do not match their reference): no number rather than one on another scale.
    out.status = ReadoutStatus::no_scale;
    out.candidate_px = out.position_px;
    out.position_px = out.position_incr = out.sigma_px = out.sigma_incr = PointerReading::kNaN;
    return;
  }
  out.position_incr = config_.scale.sign * j;
  // The shift's own noise is this frame's too: it adds to the pointer's.
  const double shift_px = tick_scale_.shift_gain(j) * tick_scale_.shift_sigma_px();
  out.sigma_incr = std::hypot(out.sigma_px, std::isfinite(shift_px) ? shift_px : 0.0) / std::abs(pitch);
  out.scale_sigma_incr = tick_scale_.map_sigma_incr(j);
  out.shift_compensated = true;
}

bool PointerReadout::track(const cv::Mat& frame, PointerReading& out) {
  const int half = config_.tuning.track_half_width_px;
  const int reach = std::max(search_.half_width(), fit_half_width()) + 1;
  const auto c0 = static_cast<int>(std::lround(last_px_));
  const PixelRange centres = intersect({c0 - half, c0 + half + 1}, valid_);
  // Beyond the search, a band of columns the pointer is not on, to learn the background.
  const int learn_reach = learning_background() ? background_exclusion_px() + 12 : 0;
  const int span = std::max(half + reach, learn_reach);
  const PixelRange columns = intersect({c0 - span, c0 + span + 1}, valid_);
  if (centres.empty()) {
    return false;
  }
  profile_.compute(frame, config_.pointer_rows, columns);
  computed_ = columns;
  const LineSearchResult found =
      search_.scan(profile_.mean(), use_, columns, centres, config_.polarity, config_.tuning.min_match_score);
  const LineCandidate& best = found.best;
  if (!best.found || best.amplitude_dn < config_.tuning.min_contrast_dn) {
    return false;
  }
  // A best candidate on the search border means the pointer may lie beyond it.
  if ((best.column == centres.begin && centres.begin > valid_.begin) ||
      (best.column == centres.end - 1 && centres.end < valid_.end)) {
    return false;
  }
  out.mode = ReadoutMode::tracked;
  fit_candidate(frame, best, out);
  return out.ok();
}

void PointerReadout::rebuild_use(bool with_ticks, double tick_offset_px) {
  std::copy(base_use_.begin(), base_use_.end(), use_.begin());
  if (with_ticks) {
    comb_.mask_ticks(tick_offset_px, config_.tuning.tick_mask_half_width_px, use_);
  }
}

void PointerReadout::acquire(const cv::Mat& frame, PointerReading& out) {
  const ReadoutTuning& t = config_.tuning;
  profile_.compute(frame, config_.pointer_rows, valid_);
  computed_ = valid_;
  const auto& mean = profile_.mean();
  const auto& clipped = profile_.clipped();

  // Frame-level checks: a saturated or black band has no pointer to look for.
  double clipped_pixels = 0.0;
  double sum = 0.0;
  double peak = 0.0;
  for (int x = valid_.begin; x < valid_.end; ++x) {
    clipped_pixels += clipped[static_cast<std::size_t>(x)];
    sum += mean[static_cast<std::size_t>(x)];
    peak = std::max(peak, mean[static_cast<std::size_t>(x)]);
  }
  const double pixels = static_cast<double>(valid_.size()) * config_.pointer_rows.size();
  if (clipped_pixels > kFrameSaturatedFraction * pixels) {
    out.status = ReadoutStatus::saturated;
    return;
  }
  const double level = config_.polarity == Polarity::dark ? sum / valid_.size() : peak;
  if (level < t.too_dark_dn) {
    out.status = ReadoutStatus::too_dark;
    out.ground_dn = config_.polarity == Polarity::dark ? level : PointerReading::kNaN;
    return;
  }

  // Search without the tick mask, then decide from the rest of the band whether it
  // shows ticks; if so, mask them and search again.
  rebuild_use(false, 0.0);
  LineSearchResult found = search_.scan(mean, use_, valid_, valid_, config_.polarity, t.min_match_score);
  masking_active_ = false;
  if (t.tick_masking != TickMasking::off) {
    const int reach = fit_half_width() + 1;
    const PixelRange exclude =
        found.best.found ? PixelRange{found.best.column - reach, found.best.column + reach + 1} : PixelRange{};
    const CombMeasurement comb = comb_.detect(mean, valid_, exclude, config_.polarity, t.tick_detect_dn);
    const bool seen = comb.valid;
    if (t.tick_masking == TickMasking::on || seen) {
      masking_active_ = true;
      // Where the band shows the ticks; the configured scale if it does not.
      tick_offset_px_ = seen ? comb.offset_px : config_.scale.zero_px;
      mask_shift_px_ = current_shift_px();
      rebuild_use(true, tick_offset_px_);
      found = search_.scan(mean, use_, valid_, valid_, config_.polarity, t.min_match_score);
      // Rows of the band without ticks give a clean cold start (before the background is learned).
      free_rows_ = tick_free_rows(comb_, frame, config_.pointer_rows, valid_, exclude, config_.polarity,
                                  t.tick_detect_dn, kMinTickFreeRows, row_scratch_);
    }
  }

  const LineCandidate& best = found.best;
  if (!best.found || best.amplitude_dn < t.min_contrast_dn) {
    out.status = ReadoutStatus::no_pointer;
    if (best.found) {
      out.candidate_px = best.centre_px;
      out.match_score = best.score;
      out.contrast_dn = best.amplitude_dn;
    }
    return;
  }
  fit_candidate(frame, best, out);
  if (found.second.found && found.second.amplitude_dn >= kAmbiguousAmplitudeRatio * best.amplitude_dn &&
      out.status == ReadoutStatus::ok) {
    out.confidence_flags |= confidence::ambiguous;
    out.status = ReadoutStatus::low_confidence;
    out.position_px = out.position_incr = out.sigma_px = out.sigma_incr = PointerReading::kNaN;
  }
}

FitGround PointerReadout::choose_ground(PixelRange window) const {
  if (learning_background() && background_.ready(window)) {
    return FitGround::learned;
  }
  if (!masking_active_) {
    return FitGround::flat;
  }
  return free_rows_.empty() ? FitGround::tick_masked : FitGround::tick_free_rows;
}

double PointerReadout::prepare_window(const cv::Mat& frame, PixelRange window, FitGround ground) {
  const bool free_rows = ground == FitGround::tick_free_rows;
  if (free_rows) {
    free_profile_.compute(frame, free_rows_, window);
  }
  const ColumnProfile& profile = free_rows ? free_profile_ : profile_;
  const auto& clipped = profile.clipped();
  // Ticks are masked only when the ground is flat over rows that show them.
  const auto& mask = ground == FitGround::tick_masked ? use_ : base_use_;
  double clipped_pixels = 0.0;
  for (int x = window.begin; x < window.end; ++x) {
    const auto i = static_cast<std::size_t>(x);
    clipped_pixels += clipped[i];
    window_use_[static_cast<std::size_t>(x - window.begin)] = mask[i] != 0 && clipped[i] == 0 ? 1 : 0;
  }
  if (ground == FitGround::learned) {
    background_.shape(window, window_shape_);
  }
  return clipped_pixels / (static_cast<double>(window.size()) * profile.rows());
}

void PointerReadout::fit_candidate(const cv::Mat& frame, const LineCandidate& candidate, PointerReading& out) {
  const ReadoutTuning& t = config_.tuning;
  out.candidate_px = candidate.centre_px;
  out.match_score = candidate.score;
  double centre = candidate.centre_px;
  double sigma = sigma_px_;
  int half = fit_half_width();
  LineFitResult fit;
  PixelRange window{};
  // At most three passes: re-centre the window on the fitted line, or widen it for a
  // line wider than expected. Each pass is one bounded fit.
  for (int pass = 0; pass < 3; ++pass) {
    const auto c = static_cast<int>(std::lround(centre));
    window = {c - half, c + half + 1};
    if (!covers(valid_, window)) {
      out.status = ReadoutStatus::pointer_at_edge;
      return;
    }
    if (!covers(computed_, window)) {
      profile_.compute(frame, config_.pointer_rows, window);
      computed_ = {std::min(computed_.begin, window.begin), std::max(computed_.end, window.end)};
    }
    const FitGround ground = choose_ground(window);
    const double clipped_fraction = prepare_window(frame, window, ground);
    out.ground = ground;
    out.masked_columns = 0;
    for (int i = 0; i < window.size(); ++i) out.masked_columns += window_use_[static_cast<std::size_t>(i)] == 0 ? 1 : 0;
    if (clipped_fraction > t.max_saturated_fraction) {
      out.status = ReadoutStatus::saturated;
      return;
    }
    const ColumnProfile& profile = ground == FitGround::tick_free_rows ? free_profile_ : profile_;
    LineFitRequest request;
    request.profile = std::span<const double>(profile.mean().data() + window.begin, window.size());
    request.use = std::span<const std::uint8_t>(window_use_.data(), window.size());
    if (ground == FitGround::learned) {
      request.shape = std::span<const double>(window_shape_.data(), window.size());
    }
    request.first_column = window.begin;
    request.polarity = config_.polarity;
    request.centre_guess_px = centre;
    request.sigma_guess_px = sigma;
    fit = fit_line_profile(request);
    if (!fit.converged) {
      break;
    }
    const int wanted_half =
        std::clamp(static_cast<int>(std::ceil(4.0 * fit.params.sigma_px)) + 2, 6, (kMaxFitColumns - 1) / 2);
    const bool off_centre = std::abs(fit.params.centre_px - c) > 1.0;
    const bool too_narrow = wanted_half > half;
    if (!off_centre && !too_narrow) {
      break;
    }
    centre = fit.params.centre_px;
    sigma = fit.params.sigma_px;
    half = std::max(half, wanted_half);
  }
  fill_from_fit(fit, out);
  judge(out, fit);
  if (out.ok()) {
    update_noise(out.ground, fit);
  }
}

void PointerReadout::fill_from_fit(const LineFitResult& fit, PointerReading& out) {
  out.iterations = fit.iterations;
  out.fit_columns = fit.columns_used;
  if (fit.columns_used == 0) {
    return;
  }
  out.contrast_dn = fit.contrast_dn;
  out.width_px = fit.params.sigma_px;
  out.fit_rms_dn = fit.rms_dn;
  out.noise_dn = std::sqrt(noise_variance_for(out.ground, fit.residual_variance));
  out.ground_dn = fit.params.ground + fit.params.slope * (fit.params.centre_px - fit.x_ref);
  out.candidate_px = fit.params.centre_px;
}

void PointerReadout::judge(PointerReading& out, const LineFitResult& fit) const {
  const ReadoutTuning& t = config_.tuning;
  std::uint32_t flags = 0;
  if (!fit.converged) {
    flags |= confidence::not_converged;
  } else {
    if (!(out.match_score >= t.min_match_score)) flags |= confidence::weak_match;
    if (!(fit.contrast_dn >= t.min_contrast_dn)) flags |= confidence::low_contrast;
    if (!(fit.params.sigma_px >= t.min_width_px && fit.params.sigma_px <= t.max_width_px)) {
      flags |= confidence::bad_width;
    }
    if (!(fit.rms_dn <= t.max_fit_rms_ratio * std::abs(fit.contrast_dn))) flags |= confidence::poor_fit;
    if (!(fit.centre_sd_px <= t.max_sigma_px)) flags |= confidence::imprecise;
  }
  out.confidence_flags = flags;
  if (fit.converged && config_.polarity == Polarity::dark && out.ground_dn < t.too_dark_dn) {
    out.status = ReadoutStatus::too_dark;
    return;
  }
  if (flags != 0) {
    out.status = ReadoutStatus::low_confidence;
    return;
  }
  out.status = ReadoutStatus::ok;
  out.position_px = fit.params.centre_px;
  // Pooled residual variance: a per-frame estimate from ~10 degrees of freedom scatters
  // by +-45 %; an outlier frame keeps its own, larger one.
  out.sigma_px = fit.centre_sd_unit_px * std::sqrt(noise_variance_for(out.ground, fit.residual_variance));
}

bool PointerReadout::fit_pointer_rows_to_pointer(const cv::Mat& frame, double pointer_px) {
  // Rows at the ends of the band in which the pointer is missing (or only partly there)
  // would move the band's reading by the line's tilt times their offset: the map is
  // evaluated over all the rows, the pointer's profile only holds the rows it is in.
  // Seen under barrel distortion with pointer.rows set to the pointer's length: 0.013 px
  // (8e-4 incr) at 6 incr from zero, growing with the distance from the centre.
  constexpr double kPresentShare = 0.5;  // a row holds the pointer if its dip reaches this share of the median
  constexpr int kBendMarginRows = 2;     // the ends bend along the swing too (~0.6 rows for k1 = 0.1)
  const PixelRange rows = config_.pointer_rows;
  const int n = rows.size();
  const auto c = static_cast<int>(std::lround(pointer_px));
  const int half = static_cast<int>(std::ceil(3.0 * sigma_px_)) + 2;
  if (n < 12 || c - half - 1 < valid_.begin || c + half + 1 >= valid_.end) return false;
  const double sign = config_.polarity == Polarity::dark ? 1.0 : -1.0;
  std::array<double, 3 * kMaxFitColumns> dips{};  // per row
  if (n > static_cast<int>(dips.size())) return false;
  for (int i = 0; i < n; ++i) {
    const auto* row = frame.ptr<std::uint8_t>(rows.begin + i);
    const double centre = (row[c - 1] + row[c] + row[c + 1]) / 3.0;
    const double ground = (row[c - half - 1] + row[c - half] + row[c - half + 1] + row[c + half - 1] + row[c + half] +
                           row[c + half + 1]) /
                          6.0;
    dips[static_cast<std::size_t>(i)] = sign * (ground - centre);
  }
  std::array<double, 3 * kMaxFitColumns> sorted = dips;
  const auto mid = sorted.begin() + n / 2;
  std::nth_element(sorted.begin(), mid, sorted.begin() + n);
  const double median_dip = *mid;
  // The row-to-row scatter of the dip: a pointer too faint to tell rows apart changes nothing.
  double diff2 = 0.0;
  for (int i = 1; i < n; ++i) {
    const double d = dips[static_cast<std::size_t>(i)] - dips[static_cast<std::size_t>(i - 1)];
    diff2 += d * d;
  }
  const double row_noise = std::sqrt(0.5 * diff2 / std::max(1, n - 1));
  if (!(median_dip > 6.0 * row_noise)) return false;
  int top = 0;
  while (top < n && dips[static_cast<std::size_t>(top)] < kPresentShare * median_dip) ++top;
  int bottom = n;
  while (bottom > top && dips[static_cast<std::size_t>(bottom - 1)] < kPresentShare * median_dip) --bottom;
  if (top == 0 && bottom == n) return false;
  if (top > 0) top += kBendMarginRows;
  if (bottom < n) bottom -= kBendMarginRows;
  if (bottom - top < n / 2) return false;  // most of the band without the pointer: not this frame's to decide
  config_.pointer_rows = {rows.begin + top, rows.begin + bottom};
  return true;
}

void PointerReadout::learn_width(double width_px) {
  const ReadoutTuning& t = config_.tuning;
  sigma_px_ = std::clamp((1.0 - kWidthLearningRate) * sigma_px_ + kWidthLearningRate * width_px, t.min_width_px,
                         t.max_width_px);
  if (std::abs(sigma_px_ - search_.template_sigma_px()) > 0.1 * search_.template_sigma_px()) {
    search_.set_template(sigma_px_);
  }
}

void PointerReadout::update_ticks(const cv::Mat& frame, PointerReading& out) {
  if (tick_scale_.state() == TickScaleState::off || tick_scale_.state() == TickScaleState::failed) {
    return;
  }
  // Where the pointer crosses the tick rows, its columns are not ticks.
  const bool overlap = tick_rows_.begin < config_.pointer_rows.end && config_.pointer_rows.begin < tick_rows_.end;
  const double pointer_px = out.ok() ? out.position_px : out.candidate_px;
  PixelRange covered{};
  if (overlap && std::isfinite(pointer_px)) {
    const int reach = fit_half_width() + 2;
    const auto x = static_cast<int>(std::lround(pointer_px));
    covered = intersect({x - reach, x + reach + 1}, {0, width_});
    std::fill(tick_usable_.begin() + covered.begin, tick_usable_.begin() + covered.end, static_cast<std::uint8_t>(0));
  }
  tick_scale_.update(frame, tick_usable_);
  std::fill(tick_usable_.begin() + covered.begin, tick_usable_.begin() + covered.end, static_cast<std::uint8_t>(1));

  const double shift = tick_scale_.shift_px();
  out.camera_shift_px = shift;
  out.camera_shift_sigma_px = tick_scale_.shift_sigma_px();
  out.camera_moved = std::isfinite(shift) && std::abs(shift) > config_.shift.threshold_px;
  if (!std::isfinite(shift)) return;
  // Keep the tick mask on the ticks if the camera moved; learn the background anew.
  if (masking_active_ && std::abs(shift - mask_shift_px_) > 0.25) {
    tick_offset_px_ += shift - mask_shift_px_;
    mask_shift_px_ = shift;
    rebuild_use(true, tick_offset_px_);
  }
  if (std::abs(shift - background_shift_px_) > kBackgroundShiftTolerancePx) {
    forget_background();
  }
}

}  // namespace gyrod::core::readout
