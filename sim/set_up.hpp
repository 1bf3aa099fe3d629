#pragma once
// A simulated set-up (`gyrosim --set-up DIR`): tape zero, the gyro at two
// settings, tracking and the azimuth measurement, all from one physical instrument with a
// true north, so that every constant and W that `gyroctl north` computes has a truth.
//
// The instrument is NOTES.md's consistent parameter set (c4T, c4, c2, c1 c3), a latitude,
// the display's scale factor C, the tape zero t_m, the true gyro north alpha_K on the
// circle and the reading Z to a target. From them (the paper's section 2):
//   w1, w2    (10), (11) with c1 c3, c2, c4          free gyro: slow swing and overtone
//   w1K, w2K  (10), (11) with c4K = c4 - c4T (19)-(22)  tracking: the tape is kept untwisted
//   w1T       sqrt(c4T) (16)                            tape zero
//   1 + kT/kK = c4 / c4K (33); the equilibrium (6) and (12), (13) give each setting's mean
//   u = (alpha_K - aS + s k C t_m) / (s (1 + k) C), the inverse of (15).
// Tracking: the operator keeps the scale zero on the pointer, on average u_k off it; the
// camera sees the fast w2K swing about u_k, the circle readings the slow w1K swing about
// N = alpha_K + s k C t_m - s (1 + k) C u_k (the torque of the untwisted tape is k C (t_m - u_k)).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/fit/synthetic_readings.hpp"
#include "sim/measurement_simulator.hpp"
#include "sim/scene_params.hpp"

namespace gyrod::sim {

/// The physical instrument and the station.
struct Instrument {
  double c4t_per_s2 = 0.0055952;  ///< NOTES.md's consistent set
  double c4_per_s2 = 0.073614;
  double c2_per_s2 = 0.24175;
  double c1c3_per_s2 = 92.49;
  double latitude_deg = 50.92;
  double c_gon_per_incr = 0.17909;  ///< the display's scale factor (Table 3 through (39))
  double t_m_incr = 0.16707;        ///< tape zero (Table 2)
  double north_gon = 307.11197;     ///< alpha_K: the true gyro north on the circle
  double target_gon = 42.3456;      ///< Z: the reading to the target
  int scale_sign = +1;
};

/// What `gyroctl north` should find: the names of its JSON output.
struct InstrumentTruth {
  double w1_rad_s = 0.0, w2_rad_s = 0.0, w1k_rad_s = 0.0, w2k_rad_s = 0.0, w1t_rad_s = 0.0;
  double one_plus_kt_kk = 0.0, kt_kk = 0.0;
  double c_gon_per_incr = 0.0, c_star_gon_per_incr = 0.0, dwe0_gon_per_incr = 0.0;
  double c1_per_s = 0.0, c2_per_s2 = 0.0, c3_per_s = 0.0, c4_per_s2 = 0.0, c4t_per_s2 = 0.0;
  double alpha_k_gon = 0.0, w_gon = 0.0;
};

/// Throws InputError for an instrument whose frequencies do not exist (c4 <= c4T, ...).
[[nodiscard]] InstrumentTruth truth_of(const Instrument& instrument);

/// The scale mean of a free gyro at setting `alpha_s_gon` (the inverse of (15)).
[[nodiscard]] double setting_mean_incr(const Instrument& instrument, double alpha_s_gon);

/// How the set-up is rendered.
struct SetUpSpec {
  Instrument instrument;
  int width_px = 640;
  int height_px = 480;
  double fps = 25.0;           ///< tape zero, settings and azimuth
  double tracking_fps = 25.0;  ///< tracking: the fast w2K swing (1.5 Hz) needs >= 4 fps
  double gyro_duration_s = 600.0;
  double tape_duration_s = 240.0;
  double tracking_duration_s = 520.0;  ///< the camera's part of the tracking run
  double alpha_s1_gon = 307.2000;      ///< the two settings (Table 3) and the azimuth's alpha_s
  double alpha_s2_gon = 307.0010;
  double alpha_s_gon = 307.0987;
  double tracking_lag_incr = 0.05;   ///< u_k: how far the operator keeps the pointer off zero on average
  core::fit::ReadingsSpec readings;  ///< the circle readings (mean, omega filled in from the instrument)
  std::uint64_t seed = 1;
};

/// One measurement of the set-up: what gyrosim renders and what the set file says of it.
struct SimulatedMeasurement {
  std::string name;  ///< the directory: tape-zero, gyro1, gyro2, tracking, azimuth
  std::string kind;  ///< tape-zero | gyro | tracking
  SimulationParams params;
  std::optional<double> alpha_s_gon;
  std::optional<double> z_gon;
  std::string note;
};

/// The five measurements in the order a surveyor takes them, each with its own seed.
[[nodiscard]] std::vector<SimulatedMeasurement> plan_set_up(const SetUpSpec& spec);

/// The circle readings of the tracking run: the slow w1K swing about N (on the tracking
/// measurement's time axis), hand-typed (core/fit/synthetic_readings.hpp).
[[nodiscard]] std::vector<core::fit::CircleReading> set_up_readings(const SetUpSpec& spec);

/// truth.json: the instrument, every measurement's truth (u1, u2, u, t_m, u_k, N, the
/// frequencies) and the constants under gyroctl north's JSON names.
[[nodiscard]] nlohmann::json set_up_truth(const SetUpSpec& spec);

/// setup.toml, the set file of `gyroctl evaluate` (docs/gyroctl.md), for the directories
/// plan_set_up names and the readings file `readings_file`.
[[nodiscard]] std::string set_up_file_text(const SetUpSpec& spec, const std::string& readings_file);

/// The scene of the paper's display scaled to `width_px` x `height_px` (rows, scale).
[[nodiscard]] SceneParams scaled_scene(int width_px, int height_px);

}  // namespace gyrod::sim
