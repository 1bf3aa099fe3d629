#pragma once
// The gyro's pointer motion on the gyro scale: the damped oscillation of the paper's
// model (40), extended by an offset drift and the fast overtone seen on the display:
//   u(t) = b + d t + A e^{lam t} cos(w t + phi) + A2 e^{lam2 t} cos(w2 t + phi2)
// All positions in increments (incr), times in seconds, rates in 1/s and rad/s.

namespace gyrod::core {

/// One damped cosine term A e^{lam t} cos(w t + phi).
struct DampedCosine {
  double amplitude_incr = 0.0;
  double damping_per_s = 0.0;  ///< lam; negative for a decaying oscillation
  double omega_rad_s = 0.0;
  double phase_rad = 0.0;

  [[nodiscard]] double at(double t_s) const;
  [[nodiscard]] double derivative_at(double t_s) const;  ///< du/dt in incr/s
};

/// The full signal model; the paper's (40) is the special case drift = 0, no overtone.
struct OscillationModel {
  double mean_incr = 0.0;         ///< b, the oscillation's mean position
  double drift_incr_per_s = 0.0;  ///< d, slow offset drift (tape zero: ~1e-4 incr/s)
  DampedCosine main;              ///< the slow gyro or tape oscillation
  DampedCosine overtone;          ///< the fast overtone (w2 ~ 9.63 rad/s); amplitude 0 = none

  [[nodiscard]] double position_at(double t_s) const;
  [[nodiscard]] double velocity_at(double t_s) const;  ///< incr/s

  /// Reference sets at the end of the paper's measurements (NOTES.md, Table 2).
  /// The gyro set carries the overtone w2 = 9.6336 rad/s (NOTES.md, physics) with a
  /// small amplitude; the tape-zero set carries the observed drift (~0.02 incr / 200 s).
  [[nodiscard]] static OscillationModel paper_gyro();
  [[nodiscard]] static OscillationModel paper_tape_zero();
};

}  // namespace gyrod::core
