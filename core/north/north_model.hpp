#pragma once
// The chain of the paper's equations from the inputs to every result, written once as
// a template over the scalar type: evaluated with double for the values and the Monte
// Carlo propagation, and with forward-mode automatic differentiation for the exact
// Jacobian of the first-order propagation (errata 3: the printed partial derivatives
// (54) have slips, so none are typed in by hand).

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "core/north/north_inputs.hpp"
#include "core/north/north_plan.hpp"

namespace gyrod::core::north {

/// Earth rotation rate (NOTES.md, physics).
inline constexpr double kEarthRotationRadS = 7.2921159e-5;

enum class OutputId : std::size_t {
  one_plus_kt_kk,          ///< 1 + kT/kK: (37), (33) or given
  kt_kk,                   ///< kT/kK
  c_gon_per_incr,          ///< C: (38) or given
  c_star_gon_per_incr,     ///< C* = (1 + kT/kK) C (24), (64)
  dwe0_gon_per_incr,       ///< dW_E^0 = (kT/kK) C cos(lat) (60)
  one_plus_kt_kk_torsion,  ///< (33) beside (37), a cross-check
  c1_per_s,                ///< L_K / J_Y (32)
  c2_per_s2,               ///< G a / J_Y (26) or (27)
  c3_per_s,                ///< L_K / J_Z (30)
  c4_per_s2,               ///< (L_K w_E cos(lat) + k_T) / J_Z (28) or (33)
  c4t_per_s2,              ///< k_T / J_Z = w1t^2 (25)
  alpha_k_gon,             ///< gyro north on the circle (15)
  w_gon,                   ///< W = Z - alpha_K (errata 2)
  e_gon,                   ///< instrument constant E: entered or from a known line
  azimuth_gon,             ///< A = W + E
  grid_bearing_gon,        ///< t = A - gamma
  alpha_k_tracking_gon,    ///< gyro north from tracking: (15) with the readings' mean and the tracking's u
  alpha_k_difference_gon,  ///< alpha_K (15) - alpha_K from tracking: two independent norths compared
};

inline constexpr std::size_t kOutputCount = static_cast<std::size_t>(OutputId::alpha_k_difference_gon) + 1;

/// The position of a result in OutputValues.
[[nodiscard]] constexpr std::size_t index(OutputId id) {
  return static_cast<std::size_t>(id);
}

enum class OutputKind {
  value,       ///< a plain number
  direction,   ///< gon in [0, 400)
  difference,  ///< gon in (-200, 200]
};

/// The JSON key of a result, e.g. "w_gon"; its twin "<key>_sigma" holds the sigma.
[[nodiscard]] std::string_view output_name(OutputId id);
[[nodiscard]] OutputKind output_kind(OutputId id);

template <class T>
using OutputValues = std::array<std::optional<T>, kOutputCount>;

/// Every result the plan allows, from the input values x (absent inputs: any value,
/// unused). Directions are normalised to [0, 400), differences to (-200, 200].
/// Instantiated for double and for the automatic-differentiation scalar.
template <class T>
[[nodiscard]] OutputValues<T> evaluate_north(const NorthPlan& plan, int scale_sign, const InputValues<T>& x);

}  // namespace gyrod::core::north
