#pragma once
// The pointer's cross-profile on the simulated display (PointerShape, scene_params.hpp):
// its coverage (0 = bare scale, 1 = fully covered at the line's centre before defocus) as
// a function of the display column relative to the pointer's centre, averaged over an
// interval (a pixel's footprint), in closed form for every shape:
//   gaussian  exp(-t^2 / 2 s^2)
//   bar       Phi((t + W/2) / e) - Phi((t - W/2) / e)        (a box of width W, soft edges e)
//   shadowed  two-piece Gaussian (s left, s_r right) + (shadow_depth / pointer_depth) *
//             exp(-(t - o)^2 / 2 s_s^2)
// Defocus (a Gaussian of sigma d) widens every Gaussian to hypot(s, d) keeping its area;
// for the two-piece line each flank is widened (an approximation: its peak stays put).

#include "sim/scene_params.hpp"

namespace gyrod::sim {

class PointerProfile {
 public:
  /// The scene's pointer, with its defocus. Throws InputError for an inconsistent shape.
  explicit PointerProfile(const SceneParams& scene);

  /// Mean coverage over [centre + a, centre + b] (b > a), display px.
  [[nodiscard]] double mean_over(double a, double b) const;

  /// Beyond this distance from the centre the coverage is < 1e-10: nothing to draw.
  [[nodiscard]] double reach_px() const { return reach_px_; }

 private:
  PointerKind kind_;
  double sigma_left_px_;   // gaussian: sigma; shadowed: left flank
  double sigma_right_px_;  // shadowed: right flank
  double peak_scale_;      // defocus lowers the peak
  double bar_half_width_px_;
  double edge_sigma_px_;
  double shadow_ratio_;  // shadow peak relative to the line's (after defocus)
  double shadow_offset_px_;
  double shadow_sigma_px_;
  double reach_px_;
};

}  // namespace gyrod::sim
