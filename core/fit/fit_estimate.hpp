#pragma once
// What the fitter says after every sample, and at the end: the parameters of model (40)
// with drift and overtone, each with its standard deviation, the state and its
// criterion in words. A parameter the data do not determine yet is absent
// (std::nullopt), never a confident wrong number; the daemon omits absent fields.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "core/fit/fit_config.hpp"

namespace gyrod::core::fit {

struct ParameterEstimate {
  double value = 0.0;
  double sigma = 0.0;  ///< standard deviation (covariance scaled by the residual variance)
};

enum class FitState {
  acquiring,   ///< the data do not determine the oscillation yet (no mean is given)
  estimating,  ///< the oscillation is determined; sigma_b is above the target
  converged,   ///< sigma_b at or below the configured target: the surveyor may stop
  /// The model does not describe the data (a check of docs/fitter.md, "Checks", failed):
  /// the mean is given with its honestly inflated sigma, never as converged; the
  /// criterion says which check and what it measured.
  suspect,
};

[[nodiscard]] std::string_view to_string(FitState state);

/// The fast overtone A2 e^{lam2 t} cos(w2 t + phi2), when it was found and is significant.
struct OvertoneEstimate {
  ParameterEstimate amplitude_incr;
  ParameterEstimate damping_per_s;
  ParameterEstimate omega_rad_s;
  ParameterEstimate phase_rad;
};

/// Fixed text storage of the estimate (no allocation per frame); NUL-terminated.
using FitText = std::array<char, 224>;

/// Something the surveyor must hear about, happening at one sample (docs/fitter.md,
/// "Events"): a run of frames the robust loss rejects, and the state turning suspect.
enum class FitEventKind {
  rejected_run,      ///< the robust loss rejects a run of frames (camera knocked? misreads?)
  rejected_run_end,  ///< frames fit the swing again
  suspect,           ///< the state became suspect (another check than a rejected run)
  suspect_end,       ///< no check fails any more
};

[[nodiscard]] std::string_view to_string(FitEventKind kind);

struct FitEvent {
  FitEventKind kind = FitEventKind::rejected_run;
  double t_s = 0.0;         ///< the sample at which it was seen
  double since_t_s = 0.0;   ///< when the condition began (the run's first rejected frame; the suspect state's start)
  std::int64_t frames = 0;  ///< rejected_run, rejected_run_end: frames rejected in the run
  FitText message{};

  [[nodiscard]] std::string_view message_text() const { return {message.data()}; }
};

/// What the checks of the fit against the data measured (docs/fitter.md, "Checks").
struct FitChecks {
  /// Residual chi-square per degree of freedom against the readout's own sigma (samples
  /// given with a sigma); ~1 when the model fits and the readout's sigma is honest.
  std::optional<double> chi2_per_dof;
  /// Variance of residual block means over what white noise would give, at the block
  /// length where it is largest (batch means: the variance inflation of a mean).
  std::optional<double> block_variance_ratio;
  std::optional<double> block_s;  ///< the block length of block_variance_ratio
  /// Factor applied to every statistical sigma: sqrt(N / N_effective), >= 1.
  double sigma_inflation = 1.0;
  /// Fraction of the frames of the recent window the robust loss rejected on arrival.
  std::optional<double> rejected_recent_fraction;
};

struct FitEstimate {
  FitState state = FitState::acquiring;
  /// Why the state is what it is, in words, e.g. "sigma_b 4.1e-04 <= target 1.0e-03 incr".
  /// Fixed storage: producing it never allocates. NUL-terminated; use criterion_text().
  FitText criterion{};

  /// b of (40): the mean position at t = 0. Its sigma is the total: the statistical and
  /// the systematic part added in quadrature.
  std::optional<ParameterEstimate> mean_incr;
  std::optional<double> mean_sigma_stat_incr;         ///< the part of sigma_b that averages down with the data
  std::optional<double> mean_sigma_sys_incr;          ///< the part that does not (scale map, ...; set by the caller)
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

  FitChecks checks;
  /// The data swing at a period that another kind of measurement expects (the kind's
  /// check, docs/fitter.md): that kind; the criterion says so in words.
  std::optional<MeasurementKind> likely_kind;
  /// Set on the sample at which an event happened, for that sample only.
  std::optional<FitEvent> event;

  std::int64_t samples_used = 0;      ///< samples that enter the fit (weight > 0)
  std::int64_t samples_rejected = 0;  ///< outliers of the robust loss (flagged)
  std::int64_t samples_invalid = 0;   ///< not finite, or time not increasing: never stored
  double span_s = 0.0;                ///< time from the first to the last sample

  [[nodiscard]] std::string_view criterion_text() const { return {criterion.data()}; }
};

}  // namespace gyrod::core::fit
