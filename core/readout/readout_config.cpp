#include "core/readout/readout_config.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace gyrod::core::readout {

namespace {

bool finite(double v) {
  return std::isfinite(v);
}

}  // namespace

Polarity parse_polarity(std::string_view text, std::string_view key) {
  if (text == "dark") {
    return Polarity::dark;
  }
  if (text == "bright") {
    return Polarity::bright;
  }
  throw InputError(std::string(key) + " = '" + std::string(text) +
                   "': use \"dark\" (dark pointer on a bright scale) or \"bright\" (light-mark on a dark scale)");
}

std::string_view name(Polarity polarity) {
  return polarity == Polarity::dark ? "dark" : "bright";
}

ScaleMode parse_scale_mode(std::string_view text, std::string_view key) {
  if (text == "ticks") {
    return ScaleMode::ticks;
  }
  if (text == "linear") {
    return ScaleMode::linear;
  }
  throw InputError(std::string(key) + " = '" + std::string(text) +
                   "': use \"ticks\" (through the ticks seen in every frame) or \"linear\" (the fixed zero_px and "
                   "px_per_incr)");
}

std::string_view name(ScaleMode mode) {
  return mode == ScaleMode::ticks ? "ticks" : "linear";
}

TickMasking parse_tick_masking(std::string_view text, std::string_view key) {
  if (text == "auto") {
    return TickMasking::automatic;
  }
  if (text == "on") {
    return TickMasking::on;
  }
  if (text == "off") {
    return TickMasking::off;
  }
  throw InputError(std::string(key) + " = '" + std::string(text) + "': use \"auto\", \"on\" or \"off\"");
}

std::string_view name(TickMasking masking) {
  switch (masking) {
    case TickMasking::automatic:
      return "auto";
    case TickMasking::on:
      return "on";
    case TickMasking::off:
      return "off";
  }
  return "unknown";
}

void validate(const ReadoutConfig& config) {
  check(config, [](std::string_view key, std::string_view expected) {
    throw InputError("readout config: " + std::string(key) + " " + std::string(expected));
  });
}

void check(const ReadoutConfig& c, const std::function<void(std::string_view key, std::string_view expected)>& report) {
  const auto require = [&report](bool condition, std::string_view key, std::string_view expected) {
    if (!condition) report(key, expected);
  };
  require(finite(c.scale.zero_px) && std::abs(c.scale.zero_px) < 1e5, "scale.zero_px",
          "must be a finite image column (|zero_px| < 1e5)");
  require(finite(c.scale.px_per_incr) && c.scale.px_per_incr >= 2.0 && c.scale.px_per_incr <= 1000.0,
          "scale.px_per_incr", "must be in [2, 1000] pixels per increment");
  require(c.scale.sign == 1 || c.scale.sign == -1, "scale.sign",
          "must be 1 (increments grow to the right) or -1 (to the left)");

  require(c.image_width_px == 0 || (c.image_width_px >= 32 && c.image_width_px <= 16384), "image_width_px",
          "must be 0 (take it from the first frame) or 32..16384");
  require(c.image_height_px == 0 || (c.image_height_px >= 1 && c.image_height_px <= 16384), "image_height_px",
          "must be 0 (take it from the first frame) or 1..16384");
  require(c.pointer_rows.begin >= 0 && c.pointer_rows.end > c.pointer_rows.begin, "pointer.rows",
          "= [y0, y1] needs 0 <= y0 < y1 (half-open: y1 is one past the last row)");
  require(c.pointer_rows.size() <= 4096, "pointer.rows", "spans more than 4096 rows");
  require(c.image_height_px == 0 || c.pointer_rows.end <= c.image_height_px, "pointer.rows",
          "must lie inside the image (y1 <= image height)");
  const bool columns_given = c.pointer_columns.begin != 0 || c.pointer_columns.end != 0;
  require(!columns_given || (c.pointer_columns.begin >= 0 && c.pointer_columns.size() >= 8), "pointer.columns",
          "= [x0, x1] needs 0 <= x0 and x1 >= x0 + 8 (or leave it out for the full width)");
  require(c.image_width_px == 0 || c.pointer_columns.empty() || c.pointer_columns.end <= c.image_width_px,
          "pointer.columns", "must lie inside the image (x1 <= image width)");

  const ReadoutTuning& t = c.tuning;
  require(finite(t.pointer_sigma_px) && t.pointer_sigma_px >= 0.3 && t.pointer_sigma_px <= 20.0, "pointer.sigma_px",
          "must be in [0.3, 20] px");
  require(t.track_half_width_px >= 2 && t.track_half_width_px <= 200, "pointer.track_half_width_px",
          "must be in [2, 200] px");
  require(finite(t.min_match_score) && t.min_match_score >= 0.0 && t.min_match_score < 1.0, "pointer.min_match_score",
          "must be in [0, 1)");
  require(finite(t.min_contrast_dn) && t.min_contrast_dn > 0.0 && t.min_contrast_dn < 255.0, "pointer.min_contrast_dn",
          "must be in (0, 255) DN");
  require(finite(t.max_fit_rms_ratio) && t.max_fit_rms_ratio > 0.0 && t.max_fit_rms_ratio <= 1.0,
          "pointer.max_fit_rms_ratio", "must be in (0, 1]");
  require(finite(t.max_sigma_px) && t.max_sigma_px > 0.0, "pointer.max_sigma_px", "must be > 0 px");
  require(finite(t.min_width_px) && finite(t.max_width_px) && t.min_width_px > 0.0 && t.min_width_px < t.max_width_px,
          "pointer.min_width_px/max_width_px", "need 0 < min_width_px < max_width_px");
  require(t.pointer_sigma_px >= t.min_width_px && t.pointer_sigma_px <= t.max_width_px, "pointer.sigma_px",
          "must lie in [min_width_px, max_width_px]");
  require(finite(t.too_dark_dn) && t.too_dark_dn >= 0.0 && t.too_dark_dn < 255.0, "pointer.too_dark_dn",
          "must be in [0, 255) DN");
  require(finite(t.max_saturated_fraction) && t.max_saturated_fraction >= 0.0 && t.max_saturated_fraction <= 1.0,
          "pointer.max_saturated_fraction", "must be in [0, 1]");
  require(finite(t.tick_mask_half_width_px) && t.tick_mask_half_width_px >= 0.0 &&
              t.tick_mask_half_width_px < 0.4 * c.scale.px_per_incr,
          "pointer.tick_mask_half_width_px", "must be in [0, 0.4 * scale.px_per_incr) px");
  require(finite(t.tick_detect_dn) && t.tick_detect_dn > 0.0, "pointer.tick_detect_dn", "must be > 0 DN");

  const ShiftMonitorConfig& s = c.shift;
  const bool tick_rows_given = s.tick_rows.begin != 0 || s.tick_rows.end != 0;
  require(!tick_rows_given || (s.tick_rows.begin >= 0 && s.tick_rows.end > s.tick_rows.begin), "scale.tick_rows",
          "= [y0, y1] needs 0 <= y0 < y1 (or leave it out)");
  require(s.tick_rows.empty() || c.image_height_px == 0 || s.tick_rows.end <= c.image_height_px, "scale.tick_rows",
          "must lie inside the image (y1 <= image height)");
  require(s.interval_frames >= 1 && s.interval_frames <= 100000, "scale.shift_interval_frames",
          "must be in [1, 100000]");
  require(finite(s.threshold_px) && s.threshold_px > 0.0, "scale.shift_threshold_px", "must be > 0 px");
  require(s.reference_frames >= 1 && s.reference_frames <= 10000, "scale.reference_frames",
          "must be in [1, 10000] frames");
}

}  // namespace gyrod::core::readout
