#include "daemon/fit_curve.hpp"

#include <cmath>

namespace gyrod::daemon {

double FitCurve::main_at(double t_s) const {
  return mean_incr + drift_incr_per_s * t_s +
         amplitude_incr * std::exp(damping_per_s * t_s) * std::cos(omega_rad_s * t_s + phase_rad);
}

FitCurve fit_curve_of(const core::fit::FitEstimate& e) {
  FitCurve c;
  if (!e.mean_incr || !e.amplitude_incr || !e.omega_rad_s || !e.damping_per_s || !e.phase_rad) return c;
  c.valid = true;
  c.mean_incr = e.mean_incr->value;
  c.drift_incr_per_s = e.drift_incr_per_s ? e.drift_incr_per_s->value : 0.0;
  c.amplitude_incr = e.amplitude_incr->value;
  c.damping_per_s = e.damping_per_s->value;
  c.omega_rad_s = e.omega_rad_s->value;
  c.phase_rad = e.phase_rad->value;
  if (e.overtone) {
    c.overtone = true;
    c.overtone_amplitude_incr = e.overtone->amplitude_incr.value;
    c.overtone_damping_per_s = e.overtone->damping_per_s.value;
    c.overtone_omega_rad_s = e.overtone->omega_rad_s.value;
    c.overtone_phase_rad = e.overtone->phase_rad.value;
  }
  return c;
}

}  // namespace gyrod::daemon
