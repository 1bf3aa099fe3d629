#pragma once
// How a frame's reading goes into the oscillation fit, in one place: MeasurementPipeline
// and the trust bench (bench/trust) feed the fitter through it, so the bench measures
// gyrod's own chain. The reading goes in with the readout's sigma (the fit's checks
// compare the residuals with it), and the scale map's uncertainty becomes sigma_b's
// systematic part: no number of frames averages the scale's error away. The map's error
// is a pattern over the swing, not one number at the mean (an eyepiece's distortion
// bends it): the fitter takes its modes (PointerReadout::scale_error_field) through its
// own normal equations, so that its curvature over the swing enters with the fit's
// leverage (large while less than a period is seen). The map's sigma at the running mean
// is the fallback while there is no field.
// Readings through the linear [scale] while scale.mode is "ticks" (the tick scale could
// not be built from what the camera shows) are a scale nothing checked: the fitter is
// told so (set_outside_doubt) and the measurement stays "suspect", never "converged",
// unless the surveyor says the linear scale is meant (scale.mode = "linear").

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/fit/incremental_fitter.hpp"
#include "core/readout/pointer_reading.hpp"
#include "core/readout/pointer_readout.hpp"

namespace gyrod::daemon {

class FitFeed {
 public:
  /// Readings held while the tick map is provisional, at most (the default
  /// shift.reference_frames is 25; beyond this many, the rest of them are not fitted).
  static constexpr std::size_t kHeldCapacity = 256;

  FitFeed() { held_.reserve(kHeldCapacity); }  // the only allocation

  /// A new measurement (the fitter is new too): the systematic part starts at 0.
  void reset(core::fit::IncrementalFitter& fitter);
  /// Adds `reading` at `t_s` if it has a position. While the readout's tick map is the
  /// first frame's provisional one, the reading is held instead and false returned; the
  /// held readings go in, converted through the averaged map, before the first reading
  /// made through it. True if the fitter took samples.
  bool add(const core::readout::PointerReadout& readout, const core::readout::PointerReading& reading, double t_s,
           core::fit::IncrementalFitter& fitter);

 private:
  struct HeldReading {
    double t_s = 0.0;
    double position_px = 0.0;
    double camera_shift_px = 0.0;
    double sigma_incr = 0.0;
  };

  void add_held(const core::readout::PointerReadout& readout, core::fit::IncrementalFitter& fitter);
  void update_systematic_sigma(const core::readout::PointerReadout& readout, core::fit::IncrementalFitter& fitter);

  std::vector<HeldReading> held_;

  std::int64_t samples_ = 0;
  int scale_generation_ = -1;  ///< the map whose field the fitter has (-1: none yet)
  bool field_set_ = false;
  bool doubt_set_ = false;  ///< the fitter was told the readings' scale is unchecked
};

}  // namespace gyrod::daemon
