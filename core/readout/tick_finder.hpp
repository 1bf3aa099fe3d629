#pragma once
// Finds the scale's ticks in a column profile of the tick rows, numbers them from the
// zero tick, and fits each with the pixel-integrated line model (line_fit.hpp).
//
// The ticks are found by walking from the tick nearest the configured zero outwards,
// one local pitch at a time, so that a pitch that changes across the image (an
// eyepiece's distortion) is followed; a missing tick (under the pointer, a speck of
// dust) is stepped over, and the walk ends where the ticks fade (the eyepiece's rim).

#include <cstdint>
#include <span>

#include "core/readout/line_fit.hpp"
#include "core/readout/readout_config.hpp"

namespace gyrod::core::readout {

struct FoundTick {
  int label = 0;  ///< tick number from the zero tick, growing to the right in the image
  LineFitResult fit;
};

struct TickFinderOptions {
  double nominal_pitch_px = 15.625;  ///< scale.px_per_incr
  double zero_hint_px = 320.0;       ///< scale.zero_px: the zero tick is the one nearest this column
  Polarity polarity = Polarity::dark;
  PixelRange columns{};                  ///< where to look
  std::span<const std::uint8_t> usable;  ///< per image column, 0: step over (the pointer's place); empty: all usable
};

/// Polarity-signed sharpness of a profile: how much each column stands out from its
/// neighbours two columns away (the ground and its gradient removed; ticks are positive
/// peaks). Written for the columns in `columns`, 0 elsewhere; `s` has profile.size() values.
void tick_sharpness(std::span<const double> profile, PixelRange columns, Polarity polarity, std::span<double> s);

/// Fills `out` (at most out.size() ticks, left to right) and returns how many were
/// found; 0 if the profile shows no comb of about the nominal pitch. `scratch` must
/// hold profile.size() values. Allocates nothing.
int find_ticks(std::span<const double> profile, const TickFinderOptions& options, std::span<FoundTick> out,
               std::span<double> scratch);

/// What the found ticks say about the configured pitch that numbered them.
enum class PitchCheck : std::uint8_t {
  consistent,
  multiple,  ///< a tick-like line between most neighbours: the comb's pitch is a fraction of it
  fraction,  ///< most steps between found ticks skip labels: the configured pitch is a fraction of the comb's
};

/// Checks `ticks` (find_ticks' output, left to right) against the comb they came from:
/// `sharpness` is tick_sharpness() of the same profile (find_ticks leaves it in its
/// scratch), `usable` as in the options. Either contradiction means the readings would
/// be labelled on another scale than the display's, with small residuals to hide it.
[[nodiscard]] PitchCheck check_pitch(std::span<const FoundTick> ticks, std::span<const double> sharpness,
                                     std::span<const std::uint8_t> usable);

}  // namespace gyrod::core::readout
