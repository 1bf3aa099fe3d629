#pragma once
// w1K from the total-station readings of a tracking run ("Nachfuehren", NOTES.md): while
// the operator keeps the scale zero on the pointer, the circle readings Hz(t) follow the
// gyro's slow swing, a damped oscillation of frequency w1K about the tracking mean N:
//   Hz(t) = N + e^{lam t} (a1 cos w1K t + a2 sin w1K t)          (the paper's (40) in gon)
// The readings are few (one every 20-40 s, typed in by hand) and irregular, so the start
// values (44)-(47) of the frame fitter do not apply: w1K starts from a least-squares
// periodogram (the best sinusoid over a grid of frequencies), then core's nonlinear fit
// (refit_batch: Levenberg-Marquardt and the determination test of docs/fitter.md), a
// weighted refit for the timing scatter of hand-typed readings (their error grows with
// the swing's speed), and Baarda's data snooping against mistyped digits. The covariance
// is scaled by the residual variance and inflated by dof/(dof - 2): with a dozen readings
// the estimated variance is itself uncertain, and z = error/sigma then follows Student's
// t, whose variance this factor brings back to 1 (docs/fitter.md, "Tracking readings",
// and bench_readings_fit measure it: at least 12 readings over one swing).
//
// N, the classical tracking north, is the mean direction of the scale zero over the
// swing; with the tape-zero correction of (15) it is an independent gyro north
// (docs/north.md, "Tracking north").

#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include "core/fit/fit_estimate.hpp"

namespace gyrod::core::fit {

/// One total-station reading during a tracking run.
struct CircleReading {
  double t_s = 0.0;     ///< on the measurement's time axis (s since its first frame)
  double hz_gon = 0.0;  ///< horizontal circle reading, gon in [0, 400)

  bool operator==(const CircleReading&) const = default;
};

struct ReadingsFitConfig {
  double nominal_period_s = 472.2;  ///< 2 pi / w1K of Table 3; decides the span needed
  double min_period_s = 60.0;       ///< the periodogram's band
  double max_period_s = 3600.0;
  /// Fewer readings are not fitted (docs/fitter.md: the benchmark's smallest honest set).
  std::size_t min_readings = 12;
  /// The readings must cover this fraction of the nominal period.
  double min_span_periods = 0.75;
  bool robust = true;  ///< data snooping: a reading beyond 6 studentised sigmas is a blunder, left out
  /// The weights' error model (the residuals then scale it): the reading's own error and
  /// the scatter of the moment it was taken (from reading the circle to pressing Enter;
  /// ~0 for readings a total-station link takes with their own timestamps).
  double reading_sigma_gon = 0.001;
  double timing_sigma_s = 0.3;
};

struct ReadingsFit {
  std::size_t readings = 0;  ///< given
  std::size_t used = 0;      ///< entering the fit (not rejected)
  std::size_t rejected = 0;  ///< blunders the robust loss rejected
  double span_s = 0.0;
  bool determined = false;  ///< the fields below are given
  std::string reason;       ///< why not (or "" when determined)

  std::optional<ParameterEstimate> w1k_rad_s;      ///< slow tracking frequency
  std::optional<ParameterEstimate> mean_gon;       ///< N, the tracking mean, in [0, 400)
  std::optional<ParameterEstimate> amplitude_gon;  ///< A of the swing on the circle
  std::optional<ParameterEstimate> damping_per_s;  ///< lam, negative when decaying
  std::optional<double> residual_rms_gon;
};

/// Fits the readings (any order; InputError for a non-finite value, a reading outside
/// [0, 400) gon or two readings at the same time). Too few readings, too short a span
/// or a swing the data do not determine give `determined == false` with the reason.
[[nodiscard]] ReadingsFit fit_readings(std::span<const CircleReading> readings, const ReadingsFitConfig& config = {});

}  // namespace gyrod::core::fit
