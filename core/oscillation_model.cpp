#include "core/oscillation_model.hpp"

#include <cmath>

namespace gyrod::core {

double DampedCosine::at(double t_s) const {
  if (amplitude_incr == 0.0) {
    return 0.0;
  }
  return amplitude_incr * std::exp(damping_per_s * t_s) * std::cos(omega_rad_s * t_s + phase_rad);
}

double DampedCosine::derivative_at(double t_s) const {
  if (amplitude_incr == 0.0) {
    return 0.0;
  }
  const double envelope = amplitude_incr * std::exp(damping_per_s * t_s);
  const double arg = omega_rad_s * t_s + phase_rad;
  return envelope * (damping_per_s * std::cos(arg) - omega_rad_s * std::sin(arg));
}

double OscillationModel::position_at(double t_s) const {
  return mean_incr + drift_incr_per_s * t_s + main.at(t_s) + overtone.at(t_s);
}

double OscillationModel::velocity_at(double t_s) const {
  return drift_incr_per_s + main.derivative_at(t_s) + overtone.derivative_at(t_s);
}

OscillationModel OscillationModel::paper_gyro() {
  OscillationModel m;
  m.mean_incr = 0.08114;
  m.main = {.amplitude_incr = 6.2173, .damping_per_s = -4.46e-6, .omega_rad_s = 0.01387086, .phase_rad = 5.61450};
  // The overtone's amplitude is not tabulated in the paper (Fig. 7 shows it small
  // against the 6 incr main swing); 0.01 incr keeps it visible to a fit, not dominant.
  m.overtone = {.amplitude_incr = 0.01, .damping_per_s = -1.0e-3, .omega_rad_s = 9.6336, .phase_rad = 0.0};
  return m;
}

OscillationModel OscillationModel::paper_tape_zero() {
  OscillationModel m;
  m.mean_incr = 0.16707;
  // "a trend to smaller values" of about 0.02 incr over 200 s (section 4).
  m.drift_incr_per_s = -1.0e-4;
  m.main = {.amplitude_incr = 5.7719, .damping_per_s = -5.80e-4, .omega_rad_s = 0.074801, .phase_rad = 5.24761};
  return m;
}

}  // namespace gyrod::core
