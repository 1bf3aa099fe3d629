#include "core/fit/synthetic_series.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace gyrod::core::fit {

Series make_series(const SeriesSpec& spec) {
  Series s;
  const auto frames = static_cast<std::int64_t>(std::floor(spec.duration_s * spec.frame_rate_hz + 1e-9)) + 1;
  s.t_s.reserve(static_cast<std::size_t>(frames));
  s.u_incr.reserve(static_cast<std::size_t>(frames));
  s.truth_incr.reserve(static_cast<std::size_t>(frames));
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double dt = 1.0 / spec.frame_rate_hz;
  for (std::int64_t n = 0; n < frames; ++n) {
    double t = static_cast<double>(n) * dt;
    // Draw every random number for every frame, so a frame's noise does not depend on
    // whether earlier frames were dropped.
    const double jitter = std::clamp(spec.jitter_s * gauss(rng), -0.4 * dt, 0.4 * dt);
    const double drop = uniform(rng);
    const double noise = spec.noise_incr * gauss(rng);
    if (n > 0) {
      if (drop < spec.drop_probability) continue;
      t += jitter;
    }
    const bool in_gap = std::any_of(spec.gaps.begin(), spec.gaps.end(),
                                    [t](const SeriesGap& g) { return t >= g.start_s && t < g.start_s + g.length_s; });
    if (in_gap) continue;
    const double truth = spec.signal.position_at(t);
    s.t_s.push_back(t);
    s.truth_incr.push_back(truth);
    s.u_incr.push_back(truth + noise);
  }
  return s;
}

OscillationModel tracking_signal_example() {
  OscillationModel m;
  m.mean_incr = 0.3;
  m.drift_incr_per_s = 2e-4;
  m.main = {.amplitude_incr = 0.05, .damping_per_s = -1e-3, .omega_rad_s = 9.63713452, .phase_rad = 1.0};
  return m;
}

}  // namespace gyrod::core::fit
