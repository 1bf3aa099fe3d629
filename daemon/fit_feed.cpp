#include "daemon/fit_feed.hpp"

#include <cmath>
#include <limits>

namespace gyrod::daemon {

namespace {

// The map's sigma moves with the mean, slowly: every this many samples (a few
// derivatives of the map each time: bounded work, but not needed per frame).
constexpr std::int64_t kSystematicCadence = 25;

}  // namespace

void FitFeed::reset(core::fit::IncrementalFitter& fitter) {
  held_.clear();
  samples_ = 0;
  scale_generation_ = -1;
  field_set_ = false;
  doubt_set_ = false;
  fitter.set_outside_doubt({});
  fitter.set_systematic_sigma_incr(0.0);
  fitter.set_systematic_field({});
}

bool FitFeed::add(const core::readout::PointerReadout& readout, const core::readout::PointerReading& reading,
                  double t_s, core::fit::IncrementalFitter& fitter) {
  if (!reading.ok() || !std::isfinite(reading.position_incr)) return false;
  const double sigma_incr =
      std::isfinite(reading.sigma_incr) ? reading.sigma_incr : std::numeric_limits<double>::quiet_NaN();
  // Not through the first frame's map: one frame's tick noise is a common error of every
  // reading made through it (a spurious roll, extrapolated to the pointer rows, put 25
  // readings 2.5e-3 incr off and the tape zero's omega 7 sigma off), and the averaged map
  // that follows brings its own error field, not that one. Held, and converted again
  // through the averaged map (within the first `reference_frames` frames, 1 s at 25 fps).
  if (readout.scale_provisional()) {
    if (held_.size() < held_.capacity() && std::isfinite(reading.position_px) &&
        std::isfinite(reading.camera_shift_px)) {
      held_.push_back({t_s, reading.position_px, reading.camera_shift_px, sigma_incr});
    }
    return false;
  }
  if (!held_.empty()) add_held(readout, fitter);
  if (!doubt_set_ && reading.scale_mode == core::readout::ScaleMode::linear &&
      readout.config().scale.mode == core::readout::ScaleMode::ticks) {
    // Once a measurement holds such readings, its fit is of them: the doubt stays.
    doubt_set_ = true;
    fitter.set_outside_doubt(
        "the ticks could not confirm the linear [scale] the readings go through (scale_reason says why): its error "
        "is in no sigma; scale.mode = \"linear\" accepts it");
  }
  fitter.add_sample(t_s, reading.position_incr, sigma_incr);
  update_systematic_sigma(readout, fitter);
  return true;
}

void FitFeed::add_held(const core::readout::PointerReadout& readout, core::fit::IncrementalFitter& fitter) {
  for (const HeldReading& h : held_) {
    // The shift then, in the averaged map's frame: the readout keeps the shift continuous
    // across the change of reference (TickScale::update).
    const double u_incr = readout.reconverted_incr(h.position_px, h.camera_shift_px);
    if (std::isfinite(u_incr)) fitter.add_sample(h.t_s, u_incr, h.sigma_incr);
  }
  held_.clear();
}

void FitFeed::update_systematic_sigma(const core::readout::PointerReadout& readout,
                                      core::fit::IncrementalFitter& fitter) {
  // Taken at the running mean: the map is smooth over one swing, and its error there is
  // what the swing's mean inherits. Ticks mode only (a linear scale says 0: exact by
  // definition, its error is the calibration's); NaN (scale not ready): the last stays.
  if (readout.scale_generation() != scale_generation_) {
    // A new map (the first frame's, then the averaged one):
    // its modes replace the old ones (once per map: a few hundred inversions of it).
    const core::fit::SystematicField field = readout.scale_error_field();
    scale_generation_ = readout.scale_generation();
    field_set_ = !field.empty();
    fitter.set_systematic_field(field);
    if (field_set_) fitter.set_systematic_sigma_incr(0.0);  // the field holds the map's sigma at the mean too
  }
  if (field_set_) return;
  if (samples_++ % kSystematicCadence != 0) return;
  const auto& mean = fitter.estimate().mean_incr;
  if (!mean) {
    samples_ = 0;  // try again with the next sample
    return;
  }
  const double sigma_incr = readout.scale_sigma_incr(mean->value);
  if (std::isfinite(sigma_incr) && sigma_incr >= 0.0) fitter.set_systematic_sigma_incr(sigma_incr);
}

}  // namespace gyrod::daemon
