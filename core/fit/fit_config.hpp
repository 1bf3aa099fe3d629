#pragma once
// Configuration of the oscillation fit (NOTES.md, section 3.3): which measurement it is,
// which terms the model carries beyond the paper's (40), the robust loss, priors from an
// earlier measurement of the same instrument, and when the mean counts as converged.
// Every kind has sane defaults (FitConfig::defaults_for); validate() names a bad field.

#include <optional>
#include <string_view>

namespace gyrod::core::fit {

/// What is being measured; selects the defaults (docs/fitter.md, "Kinds").
enum class MeasurementKind {
  tape_zero,  ///< gyro not spinning: torsion oscillation of the tape, period ~84 s, drifting zero
  gyro,       ///< free oscillation of the spinning gyro, period ~453 s, fast overtone w2 superimposed
  tracking,   ///< "Nachfuehren": the scale follows the slow swing; the scale shows the fast w2K
};

/// "tape-zero" | "gyro" | "tracking"; throws InputError naming the accepted values.
[[nodiscard]] MeasurementKind parse_measurement_kind(std::string_view text);
[[nodiscard]] std::string_view to_string(MeasurementKind kind);

/// A value known from an earlier measurement, with its standard deviation.
struct Prior {
  double value = 0.0;
  double sigma = 0.0;
};

enum class RobustLoss {
  none,   ///< plain least squares; nothing is rejected
  huber,  ///< Huber weights beyond huber_k robust sigmas, rejection beyond reject_k
};

struct FitConfig {
  MeasurementKind kind = MeasurementKind::gyro;

  /// Expected period of the main oscillation; sets the block length and lag of the start
  /// values (44)-(47) and the "period's worth" of the state. The data decide the actual w.
  double nominal_period_s = 453.0;

  bool fit_drift = false;            ///< offset drift d t (tape zero drifts ~0.02 incr per 200 s)
  bool fit_overtone = true;          ///< fast overtone A2 e^{lam2 t} cos(w2 t + phi2), found in the residual spectrum
  double overtone_min_rad_s = 5.0;   ///< band searched for the overtone
  double overtone_max_rad_s = 15.0;  ///< (w2 ~ 9.63 rad/s on the Gyromax)

  RobustLoss loss = RobustLoss::huber;
  double huber_k = 3.0;   ///< robust sigmas (1.4826 MAD of the residuals) where Huber starts
  double reject_k = 5.0;  ///< robust sigmas beyond which a sample is rejected and flagged

  std::optional<Prior> omega_prior_rad_s;    ///< w of the main oscillation
  std::optional<Prior> damping_prior_per_s;  ///< lam of the main oscillation

  double target_mean_sigma_incr = 1e-3;  ///< "converged" once sigma_b (the total) is at or below this

  /// Checks of the fit against the data (docs/fitter.md, "Checks"). A failed check makes
  /// the state "suspect" (never "converged") with the reason in words.
  /// Residual chi-square against the readout's sigma and residual whiteness (batch
  /// means). Off for tracking, whose known slow wander of the operator's following stays
  /// in the residual (docs/fitter.md, "Known limits") and hardly touches w2K.
  bool check_residuals = true;
  double suspect_chi2_per_dof = 4.0;  ///< residual variance over the readout's sigma^2
  /// Residual block means this much above white noise, and still growing with the block
  /// length (by suspect_block_growth per 4x): correlated beyond what the blocks measure
  /// (a drift, a step), not noise whose correlation the inflated sigma accounts for.
  double suspect_block_variance_ratio = 4.0;
  double suspect_block_growth = 3.0;
  double rejection_window_s = 10.0;        ///< the recent window of the robust loss's rejections
  double suspect_rejected_fraction = 0.5;  ///< share of that window's frames rejected: a rejected run
  double rejected_run_s = 2.0;             ///< rejected frames in a row for this long: a rejected run

  /// Capacity reserved up front so that no frame allocates: the run length planned for.
  /// Longer runs work; each further 8192 samples then cost one allocation (docs/fitter.md).
  double expected_duration_s = 7200.0;
  double expected_frame_rate_hz = 25.0;

  /// Per-frame work bound of the incremental fitter: stored samples re-linearised per
  /// frame (docs/fitter.md, "Incremental scheme"). Larger values re-linearise sooner.
  int relinearisation_samples_per_frame = 96;

  [[nodiscard]] static FitConfig defaults_for(MeasurementKind kind);
};

/// Throws InputError naming the first bad field and what it must be.
void validate(const FitConfig& config);

}  // namespace gyrod::core::fit
