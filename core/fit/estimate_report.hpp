#pragma once
// From a solved fit (parameters and covariance) to what is reported: (A, phi) from
// (a1, a2) with first-order propagation of the covariance, and the decision which fields
// the data determine. A field is given only where the linearised covariance is a fair
// description of the uncertainty (docs/fitter.md, "States"): the phase uncertainty that
// w and lam leave over the span is small, the amplitude is significant, and the mean's
// sigma is well below the swing. Otherwise the state is "acquiring", with the reason.

#include <cstdint>
#include <cstdio>
#include <optional>

#include "core/fit/fit_config.hpp"
#include "core/fit/fit_estimate.hpp"
#include "core/fit/fit_model.hpp"

namespace gyrod::core::fit {

/// Thresholds of the determination test (docs/fitter.md explains and measures them).
struct DeterminationLimits {
  double max_phase_spread_rad = 0.5;     ///< sigma_w * span and sigma_lam * span, each
  double min_amplitude_snr = 5.0;        ///< A / sigma_A
  double max_mean_sigma_fraction = 0.1;  ///< sigma_b / A
  double min_overtone_snr = 3.0;         ///< A2 / sigma_A2 for the overtone to be reported
  /// |Box bias| / sigma of b and of w: above it the estimate is still ruled by the
  /// nonlinearity of a short span (biased by more than a quarter sigma).
  double max_bias_fraction = 0.25;
  /// Without a prior on w, the fitted period must lie within nominal / f .. nominal * f:
  /// a short span also fits oscillations of quite another period.
  double period_range_factor = 2.0;
  /// Without a prior on w, the span must cover this many periods (of the fitted or the
  /// nominal period, whichever is longer): a shorter arc is fitted by a whole ridge of
  /// (b, A, w, lam) whose local covariance understates the uncertainty.
  double min_span_periods = 0.25;

  /// The limits for staying determined: each loosened by `factor` (hysteresis, so that a
  /// estimate near a limit does not flicker between states).
  [[nodiscard]] DeterminationLimits relaxed(double factor) const;
};

struct SolvedFit {
  const FitModel* model = nullptr;
  ParamVector x;
  ParamMatrix covariance;
  double residual_rms_incr = 0.0;
  std::int64_t samples_used = 0;
  std::int64_t samples_rejected = 0;
  std::int64_t samples_invalid = 0;
  double span_s = 0.0;
  bool settled = true;  ///< the solver has converged (not mid-way in a damped search)
  /// Box's (1971) second-order estimate of the least-squares bias of x; nullopt: unknown.
  std::optional<ParamVector> bias;
  /// Factor on every reported statistical sigma (residual correlation: sqrt(N / N_eff)).
  double sigma_inflation = 1.0;
  /// The systematic part of sigma_b (does not average down), added in quadrature.
  double systematic_sigma_incr = 0.0;
};

/// Standard deviation of A and phi from the covariance of (a1, a2).
[[nodiscard]] ParameterEstimate amplitude_of(const ParamVector& x, const ParamMatrix& cov, int cos_index,
                                             int sin_index);
[[nodiscard]] ParameterEstimate phase_of(const ParamVector& x, const ParamMatrix& cov, int cos_index, int sin_index);

/// Fills every field of `out` (state, criterion, parameters, counts); never allocates.
/// The reported sigmas are the covariance's times fit.sigma_inflation; sigma_b is the
/// total sqrt(stat^2 + sys^2), and "converged" is decided on it. `checks` and `event`
/// are left as they are (the caller's).
void report(const SolvedFit& fit, const FitConfig& config, FitEstimate& out,
            const DeterminationLimits& limits = DeterminationLimits{});

/// Writes the criterion text (printf-style, truncated to the fixed buffer).
template <typename... Args>
void set_criterion(FitEstimate& out, const char* format, Args... args) {
  if constexpr (sizeof...(Args) == 0) {
    // A text without arguments is copied, not interpreted (-Wformat-security).
    std::snprintf(out.criterion.data(), out.criterion.size(), "%s", format);
  } else {
    std::snprintf(out.criterion.data(), out.criterion.size(), format, args...);
  }
}

/// An "acquiring" estimate: counts only, every parameter absent; the caller then sets the
/// criterion.
void clear_to_acquiring(FitEstimate& out, std::int64_t used, std::int64_t invalid, double span_s);

}  // namespace gyrod::core::fit
