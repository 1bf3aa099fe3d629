#pragma once
// Predicted time until sigma_b reaches the target: the Fisher information of the fit is
// projected forward, sample rate and noise as observed so far, along the current model.
// Future information is integrated over eighths of a period by 4-point Gauss-Legendre
// and folded into the covariance by rank-one (Sherman-Morrison) updates, so sigma_b is
// known at every node and the crossing is interpolated. The fast overtone's own future
// information is left out (it hardly couples to b). Bounded: at most `max_periods`.

#include <optional>

#include "core/fit/fit_model.hpp"

namespace gyrod::core::fit {

struct TimeToTargetInput {
  const FitModel* model = nullptr;
  ParamVector x;
  ParamMatrix covariance;  ///< current covariance (inverse information incl. priors)
  double noise_sigma_incr = 0.0;
  double sample_rate_hz = 0.0;
  double t_now_s = 0.0;
  double target_sigma_incr = 0.0;
  double max_periods = 20.0;
};

/// Seconds from t_now until sigma_b <= target (0 if already there); nullopt if the
/// target is not reached within max_periods of the main oscillation, or input is unfit.
[[nodiscard]] std::optional<double> predict_time_to_target(const TimeToTargetInput& in);

}  // namespace gyrod::core::fit
