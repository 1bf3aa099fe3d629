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

  enum class Ticks {
    absent,  ///< as if the pointer rows showed no ticks (a flat ground)
    masked,  ///< tick columns left out, ground flat
    known,   ///< the ticks' shape known exactly (what a learned background approaches)
  };

  /// Bound for the pointer at `x_px` in a frame with illumination gain `gain`, with the
  /// fit's half-window `half_window_px`.
  [[nodiscard]] core::readout::LineBound at(double x_px, double gain, int half_window_px, Ticks ticks) const;

 private:
  sim::SceneParams scene_;
  std::vector<double> ground_;  // band-mean irradiance without pointer and ticks, per column
  std::vector<double> shape_;   // band-mean irradiance with ticks / without, per column
  std::vector<int> masked_;
  double noise_dn_;
};

}  // namespace gyrod::bench
