#pragma once
// Start values of the fit, after the paper's (41)-(47):
// - (44)-(46): linear-prediction least squares u_{k+2L} = x1 u_{k+L} + x2 u_k + x3 on
//   bin means with a lag of L bins, which gives w and lam from x1 = 2 e^a cos m and
//   x2 = -e^{2a}. On raw 25 fps samples this fails (NOTES.md, pitfalls): the lag is chosen
//   so that one lag is about an eighth of the nominal period, and bins average the noise.
// - (47): with w and lam fixed the model is linear; b, (d,) a1, a2 follow by linear least
//   squares on the bin means (b jointly, which is better conditioned than b from (44)).
// Everything in double: 2 cos(w dt) = 2 - 3.1e-7 at 25 fps (NOTES.md).

#include <optional>
#include <string_view>

#include "core/fit/bin_means.hpp"
#include "core/fit/fit_config.hpp"
#include "core/fit/fit_model.hpp"

namespace gyrod::core::fit {

struct LinearPrediction {
  double omega_rad_s = 0.0;
  double damping_per_s = 0.0;
  int lag_bins = 0;
};

enum class StartFailure {
  none,
  too_few_bins,    ///< not enough filled bins for the lag
  no_oscillation,  ///< (44) has no oscillatory root: the data do not swing (yet)
  singular,        ///< the normal equations are singular (e.g. constant input)
};

[[nodiscard]] std::string_view to_string(StartFailure failure);

/// Bin length for the start values: about 1/64 of the nominal period (w B ~ 0.1 rad, so
/// the bin mean is the signal to 0.1 %), a whole number of frames, at least one frame.
[[nodiscard]] double start_bin_length_s(double nominal_period_s, double frame_interval_s);

/// (44)-(46) on the bin means, lag chosen for `nominal_period_s`; `with_drift` adds a
/// time column so that a linear drift does not bias the roots.
[[nodiscard]] std::optional<LinearPrediction> linear_prediction(const BinMeans& bins, double nominal_period_s,
                                                                bool with_drift, StartFailure* failure = nullptr);

/// (47): the linear parameters b, (d,) a1, a2 of `model` for fixed w and lam, by
/// weighted least squares on the bin means. The overtone, if the model has one, is zero.
[[nodiscard]] std::optional<ParamVector> linear_parameters(const BinMeans& bins, const FitModel& model,
                                                           double omega_rad_s, double damping_per_s);

/// Both steps: w, lam from (44) or from the priors of `config` where given, then (47).
[[nodiscard]] std::optional<ParamVector> start_values(const BinMeans& bins, const FitModel& model,
                                                      const FitConfig& config, StartFailure* failure = nullptr);

}  // namespace gyrod::core::fit
