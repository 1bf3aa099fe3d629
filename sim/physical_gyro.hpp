#pragma once
// The physical gyro (for automatic tracking): the paper's coupled equations (4)-(5)
// integrated in time, with the alidade's direction (the scale zero alpha_S, read on the
// circle) as an input, so that the simulated pointer answers a turning alidade. Divided
// by J_Y and J_Z, with the abbreviations (9), c4T = kT / J_Z (16) and c4K = c4 - c4T
// (20), and the tape's rest direction alpha_T = alpha_S + s C t_m (13):
//
//   beta''  = -c1 alpha' - c1 w_E sin(lat) - c2 beta - 2 d_beta beta'               (4)
//   alpha'' =  c3 beta'  - c4K (alpha - alpha_K) - c4T (alpha - alpha_T(t)) - 2 d_alpha alpha'  (5)
//
// The damping terms d are not in the paper (it neglects friction); they give the decay
// the paper measures (Table 2's lam) and default to the tape's. Not spinning (tape zero,
// L_K = 0): c1 = c3 = c4K = 0 (16). The pointer on the gyro scale is the gyro's
// direction relative to the scale zero, (12): u = (alpha - alpha_S) / (s C).
//
// Integration: classical fixed-step Runge-Kutta (RK4); the alidade moves linearly across
// each step. On the linear system RK4 multiplies every eigenmode by
// R(h lam) = 1 + z + z^2/2 + z^3/6 + z^4/24 per step, so its error on a mode of
// frequency w is a phase of (h w)^5 / 120 and an amplitude loss of (h w)^6 / 144 per
// step (rk4_error_bound_incr); at h = 5 ms both are below 1e-5 incr over an hour.
// Pure computation: no I/O, no clocks; time is the caller's.

#include <array>

#include "sim/set_up.hpp"

namespace gyrod::sim {

struct PhysicalGyroParams {
  Instrument instrument;  ///< c1 c3, c2, c4, c4T, latitude, C, t_m, north, scale sign (sim/set_up.hpp)
  bool spinning = true;   ///< false: tape zero (L_K = 0)
  /// d_alpha: viscous damping of the azimuth in (5), 1/s. The default is the tape-zero
  /// decay of Table 2 (lam = -d_alpha when not spinning); spinning it gives the slow
  /// swing lam ~ -d_alpha w1^2 / c4 ~ -1.5e-6 1/s (Table 2 measured -4.5e-6).
  double azimuth_damping_per_s = 5.80e-4;
  double tilt_damping_per_s = 0.0;  ///< d_beta in (4), 1/s
  double step_s = 0.005;            ///< the RK4 step h
};

/// The coefficients of (7)-(9) the integrator uses (s^-1, s^-2).
struct GyroCoefficients {
  double c1 = 0.0, c2 = 0.0, c3 = 0.0, c4k = 0.0, c4t = 0.0;
  double tilt_forcing_per_s2 = 0.0;  ///< c1 w_E sin(lat): the constant term of (4)
};

[[nodiscard]] GyroCoefficients coefficients_of(const PhysicalGyroParams& params);

/// One eigenmode of the linearised motion: alpha ~ e^{lam t} cos(w t + phi).
struct GyroMode {
  double omega_rad_s = 0.0;
  double damping_per_s = 0.0;  ///< lam, negative when decaying
};

/// The two modes (slow first) of (7)-(8) with the damping terms, from the eigenvalues
/// of the 4x4 system; `tracking` removes the tape's torque (the scale zero kept on the
/// gyro, (19)-(22)): c4 -> c4K. Undamped they are (10), (11) and (21), (22).
[[nodiscard]] std::array<GyroMode, 2> modes_of(const PhysicalGyroParams& params, bool tracking);

/// The swing to start from, as the pointer shows it at a fixed alidade (the closed-form
/// signal of sim/set_up.cpp): slow swing u = A cos(w1 t + phi), overtone A2 cos(w2 t + phi2)
/// about the equilibrium (6) at t = 0. Amplitudes in incr on the gyro scale.
struct InitialSwing {
  double amplitude_incr = 6.2173;  ///< Table 2
  double phase_rad = 5.61450;
  double overtone_amplitude_incr = 0.02;
  double overtone_phase_rad = 0.7;
};

class PhysicalGyro {
 public:
  /// Throws InputError for an instrument without two real frequencies or h <= 0.
  PhysicalGyro(const PhysicalGyroParams& params, const InitialSwing& swing, double alidade_gon);

  /// Integrates to `t_s` (>= time_s(); InputError otherwise) while the alidade turns
  /// linearly from its last direction to `alidade_gon` (the shorter way round).
  void advance_to(double t_s, double alidade_gon);

  [[nodiscard]] double time_s() const { return t_s_; }
  /// What the camera sees: (12) solved for u at the current alidade, incr.
  [[nodiscard]] double pointer_incr() const;
  /// The gyro's direction alpha on the circle, gon in [0, 400).
  [[nodiscard]] double azimuth_gon() const;
  [[nodiscard]] double azimuth_rate_rad_s() const { return y_[1]; }
  [[nodiscard]] double tilt_rad() const { return y_[2]; }
  [[nodiscard]] double alidade_gon() const;
  /// The quadratic invariant of (7)-(8) about the equilibrium at the current alidade:
  /// (beta'^2 + c2 b^2) / (2 c1) + (alpha'^2 + c4 a^2) / (2 c3), b, a the deviations
  /// (energy / L_K; for tape zero alpha'^2 / 2 + c4T a^2 / 2). Constant without damping
  /// at a fixed alidade (the gyroscopic terms do no work), falling with it.
  [[nodiscard]] double invariant() const;
  /// The equilibrium (6) at the current alidade, as the pointer shows it (incr).
  [[nodiscard]] double equilibrium_pointer_incr() const;

  [[nodiscard]] const GyroCoefficients& coefficients() const { return k_; }

 private:
  using State = std::array<double, 4>;  // alpha - alpha_K, alpha', beta, beta' (rad, rad/s)
  [[nodiscard]] State derivative(const State& y, double alidade_rad) const;
  [[nodiscard]] double equilibrium_rad(double alidade_rad) const;

  PhysicalGyroParams params_;
  GyroCoefficients k_;
  double c_rad_per_incr_;   ///< s C in rad per incr
  double tape_offset_rad_;  ///< s C t_m
  State y_{};
  double t_s_ = 0.0;
  double alidade_rad_ = 0.0;  ///< alpha_S - alpha_K, rad
};

/// The RK4 error bound on the pointer (incr) for `steps` steps of h on a swing of the
/// given amplitudes (slow, overtone), from the per-step phase and amplitude errors of the
/// two modes (see above); the comparison tests take it with a margin.
[[nodiscard]] double rk4_error_bound_incr(double h_s, double steps, const std::array<GyroMode, 2>& modes,
                                          double amplitude_incr, double overtone_amplitude_incr);

}  // namespace gyrod::sim
