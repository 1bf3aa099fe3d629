#pragma once
// Helpers shared by the fitter's tests: simulated series of the paper's sets and a run
// of the incremental fitter over one.

#include <cmath>
#include <functional>

#include "core/fit/incremental_fitter.hpp"
#include "core/fit/synthetic_series.hpp"

namespace gyrod::core::fit::testing {

inline SeriesSpec gyro_spec(double duration_s, double noise_incr, std::uint64_t seed) {
  SeriesSpec s;
  s.signal = OscillationModel::paper_gyro();
  s.duration_s = duration_s;
  s.noise_incr = noise_incr;
  s.seed = seed;
  return s;
}

inline SeriesSpec tape_zero_spec(double duration_s, double noise_incr, std::uint64_t seed) {
  SeriesSpec s = gyro_spec(duration_s, noise_incr, seed);
  s.signal = OscillationModel::paper_tape_zero();
  return s;
}

/// Feeds every sample; `after_each(i, estimate)` sees the running estimate.
inline void run(IncrementalFitter& f, const Series& s,
                const std::function<void(std::size_t, const FitEstimate&)>& after_each = {}) {
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    f.add_sample(s.t_s[i], s.u_incr[i]);
    if (after_each) after_each(i, f.estimate());
  }
}

/// Misreads: from sample `first`, every `every`-th sample locks onto a scale tick
/// 3..12 px (0.19..0.77 incr at 1 px = 0.064 incr) away. Returns how many.
inline std::size_t add_misreads(Series& s, std::size_t first, std::size_t every) {
  std::size_t n = 0;
  for (std::size_t i = first; i < s.u_incr.size(); i += every, ++n) {
    s.u_incr[i] += (i % 2 ? 1.0 : -1.0) * 0.064 * static_cast<double>(3 + i % 10);
  }
  return n;
}

/// A bump: the instrument is knocked at `t0_s` and rings down (0.8 incr, ~4 s).
inline void add_bump(Series& s, double t0_s) {
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    const double dt = s.t_s[i] - t0_s;
    if (dt >= 0.0 && dt < 8.0) s.u_incr[i] += 0.8 * std::exp(-dt / 1.5) * std::cos(6.0 * dt);
  }
}

/// (estimate - truth) / sigma.
inline double z(const ParameterEstimate& e, double truth) {
  return (e.value - truth) / e.sigma;
}

}  // namespace gyrod::core::fit::testing
