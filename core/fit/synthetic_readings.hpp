#pragma once
// Simulated total-station readings of a tracking run, for the readings fit's tests and
// benchmark and for the simulated set-up (sim/set_up.hpp): the circle follows the gyro's
// slow swing Hz(t) = N + A e^{lam t} cos(w1K t + phi); the operator reads it at irregular
// moments and presses Enter a little later (a lag that varies from reading to reading),
// and each reading has the total station's own error. Deterministic for a given seed.

#include <cstdint>
#include <vector>

#include "core/fit/readings_fit.hpp"

namespace gyrod::core::fit {

struct ReadingsSpec {
  double mean_gon = 307.1;          ///< N, the tracking mean
  double amplitude_gon = 2.0;       ///< A of the swing on the circle
  double omega_rad_s = 0.01330603;  ///< w1K (Table 3)
  double damping_per_s = -4.5e-6;
  double phase_rad = 0.3;
  double start_s = 5.0;       ///< the first reading's nominal time
  double span_s = 472.2;      ///< from the first to the last nominal time
  int count = 16;             ///< readings
  double irregularity = 0.4;  ///< each reading within +- this fraction of a step of its nominal time
  double noise_gon = 0.001;   ///< the total station's reading error (1 sigma)
  double lag_mean_s = 1.5;    ///< from reading the circle to the timestamp (Enter): shifts the phase only
  double lag_sigma_s = 0.3;   ///< its scatter: noise of A w1K lag_sigma at the swing's fastest
  std::uint64_t seed = 1;
};

/// Hz(t) without errors, gon in [0, 400).
[[nodiscard]] double true_reading_gon(const ReadingsSpec& spec, double t_s);

/// The readings, in time order, stamped with the time of Enter.
[[nodiscard]] std::vector<CircleReading> make_readings(const ReadingsSpec& spec);

}  // namespace gyrod::core::fit
