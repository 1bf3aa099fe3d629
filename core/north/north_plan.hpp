#pragma once
// Which of the paper's equations a measurement set allows, decided from which inputs
// are present (docs/north.md, "Partial and ambiguous input"). A stage whose inputs are
// all absent is skipped and its results omitted; a stage whose inputs are partly
// present, or a quantity given two ways, is an InputError naming the fields.

#include <string>
#include <vector>

#include "core/north/north_inputs.hpp"

namespace gyrod::core::north {

enum class KtKkSource {
  tracking,  ///< (37) from w1, w2, w1k, w2k
  torsion,   ///< (33) from w1, w2, w1t, w2t via (25)-(28)
  given,     ///< one_plus_kt_kk
};

enum class CSource {
  settings,  ///< (24), (38) from alpha_s1, alpha_s2, u1, u2
  given,     ///< c_gon_per_incr
};

enum class ParameterSetSource {
  none,
  torsion,   ///< (25)-(32): w1t and the pendulum frequency w2t
  tracking,  ///< w1t with 1 + kT/kK from tracking: c4 from (33), c2 from (27)
};

enum class ESource {
  none,
  entered,             ///< e_gon
  known_azimuth,       ///< E = known_azimuth_gon - W
  known_grid_bearing,  ///< E = known_grid_bearing_gon + gamma - W
};

struct NorthPlan {
  KtKkSource kt_kk = KtKkSource::given;
  CSource c = CSource::given;
  ParameterSetSource parameter_set = ParameterSetSource::none;
  bool torsion_cross_check = false;  ///< (33) beside (37) when w1t, w2t and tracking are all given
  bool gyro_north = false;           ///< alpha_K (15): t_m, u, alpha_s
  bool tracking_north = false;       ///< alpha_K from tracking: t_m, alpha_s_k, u_k
  bool weisung = false;              ///< W = Z - alpha_K: also z
  ESource e = ESource::none;
  bool azimuth = false;            ///< A = W + E (E entered)
  bool grid_bearing = false;       ///< t = A - gamma
  std::vector<std::string> notes;  ///< what was omitted or left unused, and why
};

/// Decides the plan; throws InputError for a missing, partial or ambiguous input.
[[nodiscard]] NorthPlan plan_north(const NorthInputs& inputs);

}  // namespace gyrod::core::north
