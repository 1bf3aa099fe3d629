#pragma once
// The running fit as a curve: every parameter of the model (core/oscillation_model.hpp)
// the FRAME fields leave out (the phases, the overtone's amplitude and damping), so that
// the socket thread can draw the current fitted curve for HISTORY without asking the
// processing thread. Carried in FrameRecord (not published in FRAME); trivially copyable.

#include "core/fit/fit_estimate.hpp"

namespace gyrod::daemon {

struct FitCurve {
  bool valid = false;  ///< the fit has a mean, amplitude, frequency, damping and phase
  double mean_incr = 0.0;
  double drift_incr_per_s = 0.0;
  double amplitude_incr = 0.0;
  double damping_per_s = 0.0;
  double omega_rad_s = 0.0;
  double phase_rad = 0.0;
  bool overtone = false;
  double overtone_amplitude_incr = 0.0;
  double overtone_damping_per_s = 0.0;
  double overtone_omega_rad_s = 0.0;
  double overtone_phase_rad = 0.0;

  /// b + d t + A e^{lam t} cos(w t + phi): the main term (the overtone averages out of
  /// decimated samples). Only when valid.
  [[nodiscard]] double main_at(double t_s) const;

  bool operator==(const FitCurve&) const = default;
};

/// The curve of a running estimate (invalid while the estimate has no complete main term).
[[nodiscard]] FitCurve fit_curve_of(const core::fit::FitEstimate& estimate);

}  // namespace gyrod::daemon
