#pragma once
// The paper's own inputs (NOTES.md): Table 3 (calibration), Table 2 (u, t_m and the
// tape's torsion frequency w1t) and the total-station sigmas of section 4.1. The
// paper states neither alpha_s, z nor the latitude: these are illustrative values
// (alpha_s consistent with Table 3, the latitude of Freiberg).

#include "core/north/north_inputs.hpp"

namespace gyrod::core::north::testing {

inline constexpr double kFreibergLatitudeDeg = 50.92;

/// Table 2's u and t_m (least-squares sigmas), an illustrative alpha_s and z with the
/// total station's 1e-3 gon, and the latitude and scale sign.
inline void add_paper_azimuth(NorthInputs& in) {
  using enum InputId;
  in.scale_sign = +1;
  in.set(t_m, {0.16707, 4.2e-4});
  in.set(u, {0.08114, 1.4e-4});
  in.set(alpha_s, {307.0987, 1.0e-3});
  in.set(z, {42.3456, 1.0e-3});
  in.set(latitude_deg, {kFreibergLatitudeDeg, 0.0});
}

/// Table 3 with Table 2's u, t_m (least-squares sigmas) and alpha_s, z: a full azimuth.
inline NorthInputs paper_table3() {
  using enum InputId;
  NorthInputs in;
  in.set(w1, {0.01384753, 13e-8});
  in.set(w2, {9.63363625, 13e-8});
  in.set(w1k, {0.01330603, 13e-8});
  in.set(w2k, {9.63713452, 13e-8});
  in.set(alpha_s1, {307.2000, 1.0e-3});
  in.set(u1, {-0.44158, 1.0e-3});
  in.set(alpha_s2, {307.0010, 1.0e-3});
  in.set(u2, {0.58512, 1.0e-3});
  add_paper_azimuth(in);
  return in;
}

/// The paper's printed constants (48), (49) with its sigmas, and the azimuth inputs of
/// section 4.1: the inputs of its s_W = 1.4e-3 gon (NOTES.md errata 2: 1.42e-3).
inline NorthInputs paper_printed_constants() {
  using enum InputId;
  NorthInputs in;
  in.set(one_plus_kt_kk, {1.08122, 3e-5});
  in.set(c_gon_per_incr, {0.1817, 1.3e-3});
  add_paper_azimuth(in);
  return in;
}

}  // namespace gyrod::core::north::testing
