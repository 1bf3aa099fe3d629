#pragma once
// The inputs of a north determination: one measurement set as `gyroctl north` reads it
// (docs/north.md). Each input has a fixed name, the key of the measurement-set file and
// of the uncertainty budget; the daemon's export uses the same names.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "core/north/quantity.hpp"

namespace gyrod::core::north {

enum class InputId : std::size_t {
  w1,                        ///< rad/s, gyro spinning, free oscillation (slow)
  w2,                        ///< rad/s, gyro spinning, fast overtone
  w1k,                       ///< rad/s, tracking ("Nachfuehren"), slow
  w2k,                       ///< rad/s, tracking, fast
  w1t,                       ///< rad/s, gyro not spinning: tape torsion (tape zero measurement)
  w2t,                       ///< rad/s, gyro not spinning: pendulum (not observable on the Gyromax)
  alpha_s1,                  ///< gon, scale-zero direction at the first setting
  alpha_s2,                  ///< gon, at the second setting
  u1,                        ///< incr, mean position at the first setting
  u2,                        ///< incr, at the second setting
  one_plus_kt_kk,            ///< 1 + kT/kK, known from an earlier calibration
  c_gon_per_incr,            ///< C, known from an earlier calibration
  t_m,                       ///< incr, tape zero
  u,                         ///< incr, mean position of the gyro for the azimuth
  alpha_s,                   ///< gon, scale-zero direction for the azimuth
  z,                         ///< gon, total-station reading to the target
  e_gon,                     ///< instrument constant E, entered
  known_azimuth_gon,         ///< astronomic azimuth of the target line (gives E)
  known_grid_bearing_gon,    ///< grid bearing of the target line (gives E, with the convergence)
  meridian_convergence_gon,  ///< gamma: grid bearing = azimuth - gamma
  alpha_s_k,                 ///< gon, tracking: the mean of the circle readings (the scale zero's mean direction)
  u_k,                       ///< incr, tracking: the mean position on the scale (how far the operator lagged)
  latitude_deg,              ///< geographic latitude (degrees, north positive)
};

inline constexpr std::size_t kInputCount = static_cast<std::size_t>(InputId::latitude_deg) + 1;

/// The position of an input in InputValues.
[[nodiscard]] constexpr std::size_t index(InputId id) {
  return static_cast<std::size_t>(id);
}

/// One number per input, indexed by InputId.
template <class T>
using InputValues = std::array<T, kInputCount>;

/// The file and budget key of an input, e.g. "alpha_s1".
[[nodiscard]] std::string_view input_name(InputId id);
/// The unit for display: "rad/s", "gon", "incr", "gon/incr", "deg" or "" (ratio).
[[nodiscard]] std::string_view input_unit(InputId id);
/// The input whose name is `name`, if any.
[[nodiscard]] std::optional<InputId> input_from_name(std::string_view name);

struct NorthInputs {
  std::array<std::optional<Quantity>, kInputCount> quantities{};
  /// +1: the gyro scale counts in the sense of the total station's circle (the
  /// paper's (12), (13), (15)); -1: against it. Required.
  std::optional<int> scale_sign;

  [[nodiscard]] bool has(InputId id) const { return quantities[static_cast<std::size_t>(id)].has_value(); }
  [[nodiscard]] const Quantity& at(InputId id) const;  ///< InputError if absent
  void set(InputId id, Quantity q) { quantities[static_cast<std::size_t>(id)] = q; }
  void erase(InputId id) { quantities[static_cast<std::size_t>(id)].reset(); }

  [[nodiscard]] InputValues<double> values() const;  ///< absent inputs: 0
  [[nodiscard]] InputValues<double> sigmas() const;  ///< absent inputs: 0
};

/// The readings taken on the total station's circle: alpha_s1, alpha_s2, alpha_s, z.
[[nodiscard]] bool is_total_station_reading(InputId id);

/// `inputs` with the sigma of every total-station reading present set to `sigma_gon`:
/// what s_W would be with another total station (the paper's section 4.1).
[[nodiscard]] NorthInputs with_total_station_sigma(NorthInputs inputs, double sigma_gon);

/// Checks every value on its own: finite values and sigmas, sigma >= 0, positive
/// frequencies, 1 + kT/kK >= 1, C > 0, |latitude| < 90 deg, scale_sign +1 or -1.
/// Throws InputError naming the field and what is expected.
void check_input_values(const NorthInputs& inputs);

}  // namespace gyrod::core::north
