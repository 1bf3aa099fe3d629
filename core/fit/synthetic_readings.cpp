#include "core/fit/synthetic_readings.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace gyrod::core::fit {

double true_reading_gon(const ReadingsSpec& spec, double t_s) {
  const double hz = spec.mean_gon + spec.amplitude_gon * std::exp(spec.damping_per_s * t_s) *
                                        std::cos(spec.omega_rad_s * t_s + spec.phase_rad);
  return hz - 400.0 * std::floor(hz / 400.0);
}

std::vector<CircleReading> make_readings(const ReadingsSpec& spec) {
  std::mt19937_64 random(spec.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<CircleReading> out;
  const double step_s = spec.count > 1 ? spec.span_s / (spec.count - 1) : 0.0;
  double last_t_s = -1e300;
  for (int i = 0; i < spec.count; ++i) {
    // Never before the measurement's first frame (t = 0).
    const double read_at_s = std::max(0.0, spec.start_s + i * step_s + spec.irregularity * step_s * uniform(random));
    const double lag_s = std::max(0.0, spec.lag_mean_s + spec.lag_sigma_s * gauss(random));
    const double stamp_s = std::max(read_at_s + lag_s, last_t_s + 1e-3);
    double hz = true_reading_gon(spec, read_at_s) + spec.noise_gon * gauss(random);
    hz -= 400.0 * std::floor(hz / 400.0);
    out.push_back({stamp_s, hz});
    last_t_s = stamp_s;
  }
  return out;
}

}  // namespace gyrod::core::fit
