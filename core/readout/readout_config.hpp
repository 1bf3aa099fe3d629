#pragma once
// Configuration of the pointer readout, as the daemon fills it from the TOML file
// (docs/readout.md lists the keys). validate() checks every field and throws
// InputError naming the TOML key and the fix.
//
// Row and column ranges are half-open everywhere: rows = [y0, y1] in TOML means image
// rows y0, y0 + 1, ..., y1 - 1 (y1 is one past the last row), as in the simulator and
// in cv::Range.

#include <cstdint>
#include <functional>
#include <string_view>

namespace gyrod::core::readout {

/// How a pointer column becomes increments.
enum class ScaleMode : std::uint8_t {
  ticks,   ///< through the ticks seen in every frame (tick_scale.hpp), whenever they are visible; else linear
  linear,  ///< the fixed linear scale below, whatever the ticks show
};

/// "ticks" | "linear"; throws InputError naming `key`.
[[nodiscard]] ScaleMode parse_scale_mode(std::string_view text, std::string_view key = "scale.mode");
[[nodiscard]] std::string_view name(ScaleMode mode);

/// The scale of a measurement. In linear mode (NOTES.md, section 3.1: a fixed linear scale)
///   position_incr = sign * (x_px - zero_px) / px_per_incr;
/// in ticks mode the labelling of the ticks seen: zero_px says which tick is zero (the
/// one nearest it), sign the direction, px_per_incr the nominal pitch.
struct ScaleConfig {
  double zero_px = 320.0;       ///< image column of scale zero
  double px_per_incr = 15.625;  ///< tick pitch in pixels (the paper: 1 px = 0.064 incr)
  int sign = +1;                ///< +1: increments grow to the right in the image; -1: to the left
  ScaleMode mode = ScaleMode::ticks;

  [[nodiscard]] double to_incr(double x_px) const { return sign * (x_px - zero_px) / px_per_incr; }
  [[nodiscard]] double to_px(double position_incr) const { return zero_px + sign * px_per_incr * position_incr; }
};

/// Half-open range [begin, end) of image rows or columns.
struct PixelRange {
  int begin = 0;
  int end = 0;

  [[nodiscard]] int size() const { return end - begin; }
  [[nodiscard]] bool empty() const { return end <= begin; }
  [[nodiscard]] bool contains(int i) const { return i >= begin && i < end; }
};

/// Dark pointer line on a bright scale (the paper's display), or a bright light-mark on a dark one.
enum class Polarity { dark, bright };

/// "dark" | "bright"; throws InputError naming `key`.
[[nodiscard]] Polarity parse_polarity(std::string_view text, std::string_view key = "pointer.polarity");
[[nodiscard]] std::string_view name(Polarity polarity);

/// Whether the known tick columns are left out of the pointer fit.
enum class TickMasking {
  automatic,  ///< when the pointer rows show the tick comb (measured at each acquisition)
  on,
  off,
};

/// "auto" | "on" | "off"; throws InputError naming `key`.
[[nodiscard]] TickMasking parse_tick_masking(std::string_view text, std::string_view key = "pointer.tick_masking");
[[nodiscard]] std::string_view name(TickMasking masking);

/// Optional tuning; the defaults suit the paper's display at 640x480.
struct ReadoutTuning {
  double pointer_sigma_px = 1.5;         ///< expected sigma of the pointer's cross-profile; refined from the fits
  int track_half_width_px = 12;          ///< tracking searches +-this many columns around the last position
  double min_match_score = 0.8;          ///< template correlation (0..1) a pointer needs
  double min_contrast_dn = 10.0;         ///< fitted depth (dark) or height (bright) of the pointer, DN
  double max_fit_rms_ratio = 0.1;        ///< fit residual RMS / contrast above this: poor fit
  double max_sigma_px = 0.2;             ///< position sigma above this: imprecise
  double min_width_px = 0.4;             ///< fitted pointer sigma must lie in [min_width_px, max_width_px]
  double max_width_px = 8.0;             ///<
  double too_dark_dn = 20.0;             ///< ground (dark) or pointer peak (bright) below this: too dark
  double max_saturated_fraction = 0.02;  ///< share of pixels at 255 in the fit window above this: saturated
  bool learn_background = true;          ///< learn the static background of the pointer rows and divide it out (dark)
  TickMasking tick_masking = TickMasking::automatic;
  double tick_mask_half_width_px = 2.0;  ///< columns whose centre is closer than this to a tick are masked
  double tick_detect_dn = 0.15;          ///< automatic masking: tick-comb amplitude (DN) that counts as ticks
};

/// The ticks watched in every frame: the tick scale (ticks mode) and the camera shift
/// (both modes; tick_scale.hpp).
struct ShiftMonitorConfig {
  bool enabled = true;        ///< linear mode: watch the ticks for camera_shift_px (ticks mode always does)
  PixelRange tick_rows{};     ///< rows showing every tick; empty: found in the measurement's first frame
  int interval_frames = 25;   ///< linear mode: watch every this many frames (25: once a second at 25 fps)
  double threshold_px = 0.3;  ///< |shift| above this raises camera_moved
  bool compensate = false;    ///< linear mode: correct position_incr by the measured shift (off: only flag it)
  int reference_frames = 25;  ///< frames averaged for the ticks' reference at the start of a measurement
};

struct ReadoutConfig {
  ScaleConfig scale;
  PixelRange pointer_rows{240, 330};  ///< [y0, y1): rows of the pointer line (TOML [pointer] rows)
  PixelRange pointer_columns{};       ///< [x0, x1): where the pointer may be read; empty: the full width
  Polarity polarity = Polarity::dark;
  int image_width_px = 0;   ///< expected frame size; 0: whatever the first frame has
  int image_height_px = 0;  ///<
  ReadoutTuning tuning;
  ShiftMonitorConfig shift;
};

/// Throws InputError naming the first bad field by its TOML key and what is expected.
void validate(const ReadoutConfig& config);
/// The same checks, every bad field reported (key, what is expected) instead of thrown:
/// the config loader places each at its line in the file (one validation for both).
void check(const ReadoutConfig& config,
           const std::function<void(std::string_view key, std::string_view expected)>& report);

}  // namespace gyrod::core::readout
