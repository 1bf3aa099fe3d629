#pragma once
// Coarse start of the fast overtone w2 (NOTES.md: the paper found it by FFT): the
// residual of the main fit is laid on the nominal frame grid (gaps stay zero), zero
// padded, transformed, and the strongest peak in the band is taken if it stands far
// enough above the median power of the band to be no noise peak. Parabolic
// interpolation of the log spectrum refines w2 to a small fraction of a bin; linear
// least squares then gives the cosine and sine amplitudes. Joint refinement with
// the main oscillation is the fit's job.

#include <optional>
#include <span>

namespace gyrod::core::fit {

struct OvertoneStart {
  double omega_rad_s = 0.0;
  double cos_incr = 0.0;  ///< c1 of c1 cos w2 t + c2 sin w2 t
  double sin_incr = 0.0;
  double peak_to_median = 0.0;  ///< detection statistic (power ratio)
};

struct OvertoneSearch {
  double min_rad_s = 5.0;
  double max_rad_s = 15.0;
  double frame_interval_s = 0.04;
  double min_peak_to_median = 30.0;  ///< chi^2(2) noise: P(ratio > 30) = 2^-30 per bin
  int max_points = 32768;            ///< grid length cap (the most recent samples are used)
};

/// `t_s` increasing, `residual_incr` the residual of the main fit at t_s.
[[nodiscard]] std::optional<OvertoneStart> find_overtone(std::span<const double> t_s,
                                                         std::span<const double> residual_incr,
                                                         const OvertoneSearch& search);

}  // namespace gyrod::core::fit
