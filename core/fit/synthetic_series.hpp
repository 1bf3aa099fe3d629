#pragma once
// Simulated readout series for the fitter's tests, benchmarks and the SciPy validation:
// the signal model sampled on a nominal frame grid with Gaussian timestamp jitter, lost
// frames and optional longer gaps (a camera unplugged), plus Gaussian readout noise.
// Deterministic for a given seed. (Full image simulation lives in sim/; the fitter
// only needs positions.)

#include <cstdint>
#include <vector>

#include "core/oscillation_model.hpp"

namespace gyrod::core::fit {

struct SeriesGap {
  double start_s = 0.0;
  double length_s = 0.0;
};

struct SeriesSpec {
  OscillationModel signal = OscillationModel::paper_gyro();
  double duration_s = 900.0;
  double frame_rate_hz = 25.0;
  double noise_incr = 0.02;        ///< sigma of the readout noise
  double jitter_s = 0.002;         ///< sigma of the timestamp jitter (clamped to 0.4 frame)
  double drop_probability = 0.01;  ///< independent lost frames
  std::vector<SeriesGap> gaps;
  std::uint64_t seed = 1;
};

struct Series {
  std::vector<double> t_s;
  std::vector<double> u_incr;      ///< truth + noise
  std::vector<double> truth_incr;  ///< signal.position_at(t)
};

[[nodiscard]] Series make_series(const SeriesSpec& spec);

/// A tracking run as the gyro scale shows it: the fast w2K (Table 3) with a small
/// amplitude on a slowly drifting offset (the operator's imperfect following).
[[nodiscard]] OscillationModel tracking_signal_example();

}  // namespace gyrod::core::fit
