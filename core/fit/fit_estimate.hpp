#pragma once
// What the fitter says after every sample, and at the end: the parameters of model (40)
// with drift and overtone, each with its standard deviation, the state and its
// criterion in words. A parameter the data do not determine yet is absent
// (std::nullopt), never a confident wrong number; the daemon omits absent fields.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace gyrod::core::fit {

struct ParameterEstimate {
  double value = 0.0;
  double sigma = 0.0;  ///< standard deviation (covariance scaled by the residual variance)
};

enum class FitState {
  acquiring,   ///< the data do not determine the oscillation yet (no mean is given)
  estimating,  ///< the oscillation is determined; sigma_b is above the target
  converged,   ///< sigma_b at or below the configured target: the surveyor may stop
};

[[nodiscard]] std::string_view to_string(FitState state);

/// The fast overtone A2 e^{lam2 t} cos(w2 t + phi2), when it was found and is significant.
struct OvertoneEstimate {
  ParameterEstimate amplitude_incr;
  ParameterEstimate damping_per_s;
  ParameterEstimate omega_rad_s;
  ParameterEstimate phase_rad;
};

struct FitEstimate {
  FitState state = FitState::acquiring;
  /// Why the state is what it is, in words, e.g. "sigma_b 4.1e-04 <= target 1.0e-03 incr".
  /// Fixed storage: producing it never allocates. NUL-terminated; use criterion_text().
  std::array<char, 160> criterion{};

  std::optional<ParameterEstimate> mean_incr;         ///< b of (40): the mean position at t = 0
  std::optional<ParameterEstimate> omega_rad_s;       ///< w
  std::optional<ParameterEstimate> amplitude_incr;    ///< A
  std::optional<ParameterEstimate> damping_per_s;     ///< lam
  std::optional<ParameterEstimate> phase_rad;         ///< phi in [0, 2 pi)
  std::optional<ParameterEstimate> drift_incr_per_s;  ///< d, when the model carries a drift
  std::optional<OvertoneEstimate> overtone;
  std::optional<double> residual_rms_incr;  ///< RMS of the residuals of the samples used
  /// Predicted time from the last sample until sigma_b reaches the target (0 once there),
  /// by projecting the Fisher information forward at the current rate and noise.
  std::optional<double> time_to_target_s;

  std::int64_t samples_used = 0;      ///< samples that enter the fit (weight > 0)
  std::int64_t samples_rejected = 0;  ///< outliers of the robust loss (flagged)
  std::int64_t samples_invalid = 0;   ///< not finite, or time not increasing: never stored
  double span_s = 0.0;                ///< time from the first to the last sample

  [[nodiscard]] std::string_view criterion_text() const { return {criterion.data()}; }
};

}  // namespace gyrod::core::fit
