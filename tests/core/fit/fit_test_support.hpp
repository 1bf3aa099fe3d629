#pragma once
// Helpers shared by the fitter's tests: simulated series of the paper's sets and a run
// of the incremental fitter over one.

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

/// (estimate - truth) / sigma.
inline double z(const ParameterEstimate& e, double truth) {
  return (e.value - truth) / e.sigma;
}

}  // namespace gyrod::core::fit::testing
