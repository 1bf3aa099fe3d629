#include "sim/physical_gyro.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include <Eigen/Eigenvalues>

#include "core/error.hpp"
#include "core/north/angle_gon.hpp"

namespace gyrod::sim {

namespace {

constexpr double kEarthRateRadS = 7.2921159e-5;  // NOTES.md

double difference_rad(double a_gon, double b_gon) {
  return core::north::normalize_difference_gon(a_gon - b_gon) * core::north::kRadPerGon;
}

// The tilt's share of a mode: from (7) for alpha = A cos(w t + phi),
// beta = g A sin(w t + phi) with g = c1 w / (c2 - w^2).
double tilt_gain(const GyroCoefficients& k, double omega) {
  const double d = k.c2 - omega * omega;
  return d == 0.0 ? 0.0 : k.c1 * omega / d;
}

}  // namespace

GyroCoefficients coefficients_of(const PhysicalGyroParams& params) {
  const Instrument& in = params.instrument;
  (void)truth_of(in);  // refuses an instrument without two real frequencies
  if (!(params.step_s > 0.0) || !(params.step_s <= 0.05)) {
    throw InputError("physical gyro: step_s must be in (0, 0.05] s (RK4 needs h w2 << 1; w2 ~ 9.6 rad/s)");
  }
  if (!(params.azimuth_damping_per_s >= 0.0) || !(params.tilt_damping_per_s >= 0.0)) {
    throw InputError("physical gyro: damping must be >= 0 1/s");
  }
  GyroCoefficients k;
  const double lat = in.latitude_deg * core::north::kRadPerDeg;
  k.c2 = in.c2_per_s2;
  k.c4t = in.c4t_per_s2;
  if (params.spinning) {
    k.c4k = in.c4_per_s2 - in.c4t_per_s2;             // (20): L_K w_E cos(lat) / J_Z
    k.c3 = k.c4k / (kEarthRateRadS * std::cos(lat));  // (30)
    k.c1 = in.c1c3_per_s2 / k.c3;
    k.tilt_forcing_per_s2 = k.c1 * kEarthRateRadS * std::sin(lat);
  }
  return k;
}

std::array<GyroMode, 2> modes_of(const PhysicalGyroParams& params, bool tracking) {
  const GyroCoefficients k = coefficients_of(params);
  const double c4 = tracking ? k.c4k : k.c4k + k.c4t;
  // x = (a, a', b, b'): a = alpha - alpha_G, b = beta - beta_G (the homogeneous (7)-(8)).
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = 1.0;
  m(1, 0) = -c4;
  m(1, 1) = -2.0 * params.azimuth_damping_per_s;
  m(1, 3) = k.c3;
  m(2, 3) = 1.0;
  m(3, 1) = -k.c1;
  m(3, 2) = -k.c2;
  m(3, 3) = -2.0 * params.tilt_damping_per_s;
  const Eigen::EigenSolver<Eigen::Matrix4d> solver(m, false);
  std::vector<GyroMode> modes;
  for (int i = 0; i < 4; ++i) {
    const std::complex<double> e = solver.eigenvalues()[i];
    if (e.imag() > 0.0) modes.push_back({e.imag(), e.real()});
  }
  if (modes.size() != 2) {
    throw InputError("physical gyro: the instrument has no two oscillating modes (damping too strong?)");
  }
  std::sort(modes.begin(), modes.end(),
            [](const GyroMode& a, const GyroMode& b) { return a.omega_rad_s < b.omega_rad_s; });
  return {modes[0], modes[1]};
}

PhysicalGyro::PhysicalGyro(const PhysicalGyroParams& params, const InitialSwing& swing, double alidade_gon)
    : params_(params), k_(coefficients_of(params)) {
  const Instrument& in = params.instrument;
  if (in.scale_sign != 1 && in.scale_sign != -1) throw InputError("physical gyro: scale_sign must be +1 or -1");
  if (!(in.c_gon_per_incr > 0.0)) throw InputError("physical gyro: c_gon_per_incr must be > 0");
  c_rad_per_incr_ = in.scale_sign * in.c_gon_per_incr * core::north::kRadPerGon;
  tape_offset_rad_ = c_rad_per_incr_ * in.t_m_incr;
  alidade_rad_ = difference_rad(alidade_gon, in.north_gon);
  // The undamped modes' shapes: alpha = G + sum A cos(w t + phi), beta = beta_G + sum g A sin(...).
  const auto modes = modes_of(PhysicalGyroParams{params.instrument, params.spinning, 0.0, 0.0, params.step_s}, false);
  const double a1 = c_rad_per_incr_ * swing.amplitude_incr;
  const double a2 = params.spinning ? c_rad_per_incr_ * swing.overtone_amplitude_incr : 0.0;  // no overtone in alpha
  const double w1 = modes[0].omega_rad_s;
  const double w2 = modes[1].omega_rad_s;
  const double g1 = tilt_gain(k_, w1);
  const double g2 = tilt_gain(k_, w2);
  const double p1 = swing.phase_rad;
  const double p2 = swing.overtone_phase_rad;
  y_[0] = equilibrium_rad(alidade_rad_) + a1 * std::cos(p1) + a2 * std::cos(p2);
  y_[1] = -a1 * w1 * std::sin(p1) - a2 * w2 * std::sin(p2);
  const double beta_g = k_.c2 > 0.0 ? -k_.tilt_forcing_per_s2 / k_.c2 : 0.0;  // (6)
  y_[2] = beta_g + g1 * a1 * std::sin(p1) + g2 * a2 * std::sin(p2);
  y_[3] = g1 * a1 * w1 * std::cos(p1) + g2 * a2 * w2 * std::cos(p2);
}

double PhysicalGyro::equilibrium_rad(double alidade_rad) const {
  // (6) with kK / J_Z = c4K, kT / J_Z = c4T, relative to alpha_K.
  return k_.c4t * (alidade_rad + tape_offset_rad_) / (k_.c4k + k_.c4t);
}

PhysicalGyro::State PhysicalGyro::derivative(const State& y, double alidade_rad) const {
  const double tape_rest = alidade_rad + tape_offset_rad_;  // (13)
  return {
      y[1],
      k_.c3 * y[3] - k_.c4k * y[0] - k_.c4t * (y[0] - tape_rest) - 2.0 * params_.azimuth_damping_per_s * y[1],  // (5)
      y[3], -k_.c1 * y[1] - k_.tilt_forcing_per_s2 - k_.c2 * y[2] - 2.0 * params_.tilt_damping_per_s * y[3]};   // (4)
}

void PhysicalGyro::advance_to(double t_s, double alidade_gon) {
  if (!(t_s >= t_s_)) throw InputError("physical gyro: time must not run backwards");
  const double a0 = alidade_rad_;
  // The shorter way round from the last direction.
  const double a1 = a0 + difference_rad(alidade_gon, params_.instrument.north_gon + a0 / core::north::kRadPerGon);
  const double span = t_s - t_s_;
  if (span == 0.0) {
    alidade_rad_ = a1;
    return;
  }
  const auto steps = static_cast<long>(std::ceil(span / params_.step_s - 1e-9));
  const double h = span / static_cast<double>(std::max(1L, steps));
  const auto at = [&](double tau) { return a0 + (a1 - a0) * (tau / span); };
  const auto axpy = [](const State& y, double s, const State& d) {
    return State{y[0] + s * d[0], y[1] + s * d[1], y[2] + s * d[2], y[3] + s * d[3]};
  };
  double tau = 0.0;
  for (long i = 0; i < std::max(1L, steps); ++i) {
    const State k1 = derivative(y_, at(tau));
    const State k2 = derivative(axpy(y_, h / 2.0, k1), at(tau + h / 2.0));
    const State k3 = derivative(axpy(y_, h / 2.0, k2), at(tau + h / 2.0));
    const State k4 = derivative(axpy(y_, h, k3), at(tau + h));
    for (std::size_t j = 0; j < 4; ++j) y_[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    tau += h;
  }
  t_s_ = t_s;
  alidade_rad_ = a1;
}

double PhysicalGyro::pointer_incr() const {
  return (y_[0] - alidade_rad_) / c_rad_per_incr_;
}

double PhysicalGyro::equilibrium_pointer_incr() const {
  return (equilibrium_rad(alidade_rad_) - alidade_rad_) / c_rad_per_incr_;
}

double PhysicalGyro::azimuth_gon() const {
  return core::north::normalize_direction_gon(params_.instrument.north_gon + y_[0] / core::north::kRadPerGon);
}

double PhysicalGyro::alidade_gon() const {
  return core::north::normalize_direction_gon(params_.instrument.north_gon + alidade_rad_ / core::north::kRadPerGon);
}

double PhysicalGyro::invariant() const {
  const double a = y_[0] - equilibrium_rad(alidade_rad_);
  const double b = y_[2] - (k_.c2 > 0.0 ? -k_.tilt_forcing_per_s2 / k_.c2 : 0.0);
  const double c4 = k_.c4k + k_.c4t;
  const double tilt = y_[3] * y_[3] + k_.c2 * b * b;
  const double azimuth = y_[1] * y_[1] + c4 * a * a;
  if (!params_.spinning) return 0.5 * (tilt + azimuth);
  return tilt / (2.0 * k_.c1) + azimuth / (2.0 * k_.c3);
}

double rk4_error_bound_incr(double h_s, double steps, const std::array<GyroMode, 2>& modes, double amplitude_incr,
                            double overtone_amplitude_incr) {
  const auto per_mode = [&](double omega, double amplitude) {
    const double z = h_s * omega;
    return std::abs(amplitude) * steps * (std::pow(z, 5) / 120.0 + std::pow(z, 6) / 144.0);
  };
  // Rounding: a few ulps (~4e-16 relative) per step on a state of a few incr, summed.
  const double rounding = 4e-16 * (std::abs(amplitude_incr) + 1.0) * std::max(1.0, steps);
  return per_mode(modes[0].omega_rad_s, amplitude_incr) + per_mode(modes[1].omega_rad_s, overtone_amplitude_incr) +
         rounding;
}

}  // namespace gyrod::sim
