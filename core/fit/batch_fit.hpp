#pragma once
// The batch fit of a whole series (NOTES.md, section 3.3): start values by the linear
// prediction (44)-(47) on bin means, polished by Levenberg-Marquardt on the bin means,
// then nonlinear least squares of (40) (with drift and overtone as configured) on the
// real timestamps, iteratively reweighted for the robust loss, with the priors as
// pseudo-observations. The covariance is the inverse information, the data part scaled
// by the residual variance. Used for references and tests; the daemon's end-of-run
// summary comes from IncrementalFitter::final_summary(), which reaches the same optimum.

#include <span>
#include <string>
#include <vector>

#include "core/fit/fit_config.hpp"
#include "core/fit/fit_estimate.hpp"
#include "core/fit/fit_model.hpp"
#include "core/fit/sample_store.hpp"

namespace gyrod::core::fit {

struct BatchFitResult {
  FitEstimate estimate;  ///< the reported fields, state and criterion
  FitModel model;        ///< the terms fitted (drift, overtone)
  ParamVector x;         ///< parameters in model's order (valid when has_fit)
  ParamMatrix covariance;
  bool has_fit = false;           ///< a nonlinear fit was carried out (even if not determined)
  double noise_sigma_incr = 0.0;  ///< sqrt(sum w r^2 / (n - p))
  /// The objective the final solve minimised, for independent references: Huber's loss
  /// with this threshold (0: plain least squares) over the samples not rejected, plus the
  /// priors weighed against data of this noise sigma.
  double huber_threshold_incr = 0.0;
  double prior_noise_sigma_incr = 0.0;
  int iterations = 0;             ///< Levenberg-Marquardt iterations, all stages
  std::vector<SampleFlag> flags;  ///< one per input sample
};

/// Throws InputError when t_s and u_incr differ in length, a finite time does not
/// increase, or the config is invalid. Non-finite samples are flagged invalid and skipped;
/// too few samples or no oscillation give an "acquiring" estimate with the reason.
[[nodiscard]] BatchFitResult fit_batch(std::span<const double> t_s, std::span<const double> u_incr,
                                       const FitConfig& config);

/// The same fit from given start values and model (no start values, no overtone
/// search): nonlinear least squares and reweighting only. For refits of growing series.
[[nodiscard]] BatchFitResult refit_batch(std::span<const double> t_s, std::span<const double> u_incr,
                                         const FitConfig& config, const FitModel& model, const ParamVector& start);

/// Median of the sampling intervals (the frame interval for bins and spectra).
[[nodiscard]] double median_interval_s(std::span<const double> t_s);

}  // namespace gyrod::core::fit
