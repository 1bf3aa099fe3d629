#pragma once
// What the readout benchmarks know about a simulated scene that a camera would not
// tell: the readout config matching it, the tick columns, the noise-free ground, and
// the Cramér–Rao bound of the pointer position in a given frame.

#include <vector>

#include "core/readout/line_position_bound.hpp"
#include "core/readout/readout_config.hpp"
#include "sim/measurement_simulator.hpp"

namespace gyrod::bench {

/// The config a surveyor would write for this scene (scale, rows, polarity); tuning
/// defaults, the pointer width not told.
[[nodiscard]] core::readout::ReadoutConfig readout_config_for(const sim::SceneParams& scene);

/// Columns within `half_width_px` of a tick of the scene's scale.
[[nodiscard]] std::vector<int> tick_columns(const sim::SceneParams& scene, double half_width_px);

/// Whether ticks are drawn in (some of) the pointer rows.
[[nodiscard]] bool ticks_in_pointer_rows(const sim::SceneParams& scene);

/// Dark-polarity scenes only (throws InputError otherwise).
class SceneBound {
 public:
  explicit SceneBound(const sim::SceneParams& scene);

  /// Bound for the pointer at `x_px` in a frame with illumination gain `gain`, with the
  /// fit's half-window `half_window_px` and, optionally, tick columns masked.
  [[nodiscard]] core::readout::LineBound at(double x_px, double gain, int half_window_px, bool mask_ticks) const;

 private:
  sim::SceneParams scene_;
  std::vector<double> ground_;  // band-mean irradiance without pointer and ticks, per column
  std::vector<int> masked_;
  double noise_dn_;
};

}  // namespace gyrod::bench
