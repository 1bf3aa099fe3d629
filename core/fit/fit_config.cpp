#include "core/fit/fit_config.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"

namespace gyrod::core::fit {

MeasurementKind parse_measurement_kind(std::string_view text) {
  if (text == "tape-zero") return MeasurementKind::tape_zero;
  if (text == "gyro") return MeasurementKind::gyro;
  if (text == "tracking") return MeasurementKind::tracking;
  throw InputError("measurement kind '" + std::string(text) + "': use 'tape-zero', 'gyro' or 'tracking'");
}

std::string_view to_string(MeasurementKind kind) {
  switch (kind) {
    case MeasurementKind::tape_zero:
      return "tape-zero";
    case MeasurementKind::gyro:
      return "gyro";
    case MeasurementKind::tracking:
      return "tracking";
  }
  return "unknown";
}

FitConfig FitConfig::defaults_for(MeasurementKind kind) {
  FitConfig c;
  c.kind = kind;
  switch (kind) {
    case MeasurementKind::gyro:
      // Table 2: w = 0.01387 rad/s; the fast overtone w2 ~ 9.63 rad/s rides on it.
      c.nominal_period_s = 453.0;
      c.fit_drift = false;
      c.fit_overtone = true;
      break;
    case MeasurementKind::tape_zero:
      // Table 2: w1T = 0.0748 rad/s; the tape zero drifts (~0.02 incr per 200 s). The
      // pendulum w2T is not observable on the Gyromax (NOTES.md, physics).
      c.nominal_period_s = 84.0;
      c.fit_drift = true;
      c.fit_overtone = false;
      break;
    case MeasurementKind::tracking:
      // The scale follows the slow swing, so the gyro scale shows the fast w2K
      // (Table 3: 9.637 rad/s) as the main oscillation; the operator's imperfect
      // following leaves a slow offset change, absorbed by the drift term.
      c.nominal_period_s = 2.0 * std::numbers::pi / 9.637;
      c.fit_drift = true;
      c.fit_overtone = false;
      c.check_residuals = false;
      break;
  }
  return c;
}

namespace {

void require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) {
    throw InputError("fit config: " + field + " " + what);
  }
}

bool positive_finite(double x) {
  return std::isfinite(x) && x > 0.0;
}

}  // namespace

void validate(const FitConfig& c) {
  require(positive_finite(c.nominal_period_s) && c.nominal_period_s < 1e6, "nominal_period_s",
          "must be a period in seconds in (0, 1e6)");
  require(positive_finite(c.overtone_min_rad_s), "overtone_min_rad_s", "must be > 0 rad/s");
  require(std::isfinite(c.overtone_max_rad_s) && c.overtone_max_rad_s > c.overtone_min_rad_s, "overtone_max_rad_s",
          "must be greater than overtone_min_rad_s");
  require(std::isfinite(c.huber_k) && c.huber_k >= 1.0, "huber_k", "must be >= 1 (robust sigmas)");
  require(std::isfinite(c.reject_k) && c.reject_k > c.huber_k, "reject_k", "must be greater than huber_k");
  if (c.omega_prior_rad_s) {
    require(positive_finite(c.omega_prior_rad_s->value), "omega prior value", "must be > 0 rad/s");
    require(positive_finite(c.omega_prior_rad_s->sigma), "omega prior sigma", "must be > 0 rad/s");
  }
  if (c.damping_prior_per_s) {
    require(std::isfinite(c.damping_prior_per_s->value), "damping prior value", "must be finite (1/s)");
    require(positive_finite(c.damping_prior_per_s->sigma), "damping prior sigma", "must be > 0 (1/s)");
  }
  require(positive_finite(c.target_mean_sigma_incr), "target_mean_sigma_incr", "must be > 0 incr");
  require(std::isfinite(c.suspect_chi2_per_dof) && c.suspect_chi2_per_dof > 1.0, "suspect_chi2_per_dof",
          "must be > 1 (chi-square per degree of freedom)");
  require(std::isfinite(c.suspect_block_variance_ratio) && c.suspect_block_variance_ratio > 1.0,
          "suspect_block_variance_ratio", "must be > 1");
  require(std::isfinite(c.suspect_block_growth) && c.suspect_block_growth > 1.0, "suspect_block_growth",
          "must be > 1 (factor per 4x block length)");
  require(positive_finite(c.rejection_window_s) && c.rejection_window_s <= 3600.0, "rejection_window_s",
          "must be in (0, 3600] s");
  require(std::isfinite(c.suspect_rejected_fraction) && c.suspect_rejected_fraction > 0.0 &&
              c.suspect_rejected_fraction <= 1.0,
          "suspect_rejected_fraction", "must be in (0, 1]");
  require(positive_finite(c.rejected_run_s) && c.rejected_run_s <= c.rejection_window_s, "rejected_run_s",
          "must be in (0, rejection_window_s] s");
  require(std::isfinite(c.expected_duration_s) && c.expected_duration_s >= 0.0 && c.expected_duration_s <= 48 * 3600.0,
          "expected_duration_s", "must be in [0, 48 h]");
  require(positive_finite(c.expected_frame_rate_hz) && c.expected_frame_rate_hz <= 1000.0, "expected_frame_rate_hz",
          "must be in (0, 1000] Hz");
  require(c.relinearisation_samples_per_frame >= 8 && c.relinearisation_samples_per_frame <= 1 << 20,
          "relinearisation_samples_per_frame", "must be in [8, 1048576]");
}

}  // namespace gyrod::core::fit
