#pragma once
// Template matching on the row-averaged profile: the paper's step 1 (section 3.2.1),
// with a template of the pointer's real width instead of a 1-px line (a thin template
// correlates better with sharp ticks than with the blurred pointer: NOTES.md) and with
// the tick columns masked.
//
// Matching a template that is constant along the pointer rows against the image band
// is the same as matching its cross-profile against the band's column profile, which
// costs a row of work instead of a 2-D correlation. At each integer column c the
// profile p over [c - R, c + R] (unmasked columns only) is regressed on a ground
// (1, u) and the template t(u) = pixel-integrated Gaussian of the expected width:
//   score     = partial correlation of p and t given the ground, polarity-signed (-1..1)
//   amplitude = regression coefficient of t, polarity-signed (DN; the line's depth)
// The score is invariant to illumination like matchTemplate's TM_CCOEFF_NORMED.

#include <array>
#include <cstdint>
#include <span>

#include "core/readout/readout_config.hpp"

namespace gyrod::core::readout {

struct LineCandidate {
  bool found = false;
  int column = 0;             ///< integer centre
  double centre_px = 0.0;     ///< parabola through the scores at column - 1, column, column + 1
  double score = 0.0;         ///< polarity-signed partial correlation
  double amplitude_dn = 0.0;  ///< polarity-signed template coefficient (about the line's depth)
};

struct LineSearchResult {
  LineCandidate best;    ///< highest amplitude among local score maxima with score >= min_score
  LineCandidate second;  ///< the next such candidate farther than 2 R from the best
  int columns_scanned = 0;
};

class LineSearch {
 public:
  static constexpr int kMaxHalfWidth = 48;

  /// Template of a line with this sigma; half-width R = ceil(3 sigma) + 1 (<= kMaxHalfWidth).
  void set_template(double sigma_px);
  [[nodiscard]] int half_width() const { return half_width_; }
  [[nodiscard]] double template_sigma_px() const { return sigma_px_; }

  /// Scans centres in [centres.begin, centres.end). `profile` and `use` are indexed by
  /// image column over [0, profile.size()); columns outside `valid` are treated as
  /// masked (not computed). Needs at least R + 3 usable columns in a window.
  [[nodiscard]] LineSearchResult scan(std::span<const double> profile, std::span<const std::uint8_t> use,
                                      PixelRange valid, PixelRange centres, Polarity polarity, double min_score) const;

  /// Score and amplitude at one centre; found = false if too few columns.
  [[nodiscard]] LineCandidate evaluate(std::span<const double> profile, std::span<const std::uint8_t> use,
                                       PixelRange valid, int centre, Polarity polarity) const;

 private:
  double sigma_px_ = 0.0;
  int half_width_ = 0;
  std::array<double, 2 * kMaxHalfWidth + 1> template_{};
};

}  // namespace gyrod::core::readout
