#pragma once
// Cramer-Rao bound of the fit: the inverse Fisher information of the fit model at given
// parameters, on given timestamps, for white Gaussian readout noise of known sigma,
// plus the priors' information. The benchmark compares the fitter's scatter with it.

#include <optional>
#include <span>

#include "core/fit/fit_config.hpp"
#include "core/fit/fit_model.hpp"
#include "core/oscillation_model.hpp"

namespace gyrod::core::fit {

/// `signal` in the parameters of `model` (a1 = A cos phi, a2 = -A sin phi).
[[nodiscard]] ParamVector parameters_of(const FitModel& model, const OscillationModel& signal);

/// The fit model `config` leads to for `signal`: drift as configured, the overtone when
/// configured and present in the signal.
[[nodiscard]] FitModel model_for(const FitConfig& config, const OscillationModel& signal);

struct CramerRaoBound {
  ParamMatrix covariance;
  double sigma_mean_incr = 0.0;
  double sigma_omega_rad_s = 0.0;
};

/// nullopt if the information is singular (too short a span for this model).
[[nodiscard]] std::optional<CramerRaoBound> cramer_rao_bound(const OscillationModel& signal,
                                                             std::span<const double> t_s, double noise_sigma_incr,
                                                             const FitConfig& config);

}  // namespace gyrod::core::fit
