#include "config/readout_settings.hpp"

namespace gyrod::config {

core::readout::ReadoutConfig readout_settings(const Config& config) {
  core::readout::ReadoutConfig r;
  r.scale = {config.scale.zero_px, config.scale.px_per_incr, config.scale.sign};
  r.pointer_rows = {config.pointer.rows[0], config.pointer.rows[1]};
  r.polarity = config.pointer.polarity;
  r.tuning.track_half_width_px = config.pointer.tracking_half_width_px;
  r.tuning.min_contrast_dn = config.pointer.min_contrast_dn;
  r.tuning.tick_masking = core::readout::parse_tick_masking(config.pointer.tick_masking, "pointer.tick_masking");
  r.shift.compensate = config.scale.compensate_camera_shift;
  r.scale.mode = core::readout::parse_scale_mode(config.scale.mode, "scale.mode");
  if (config.scale.tick_rows) r.shift.tick_rows = {(*config.scale.tick_rows)[0], (*config.scale.tick_rows)[1]};
  return r;
}

std::string_view config_key_of_readout_key(std::string_view readout_key) {
  // The readout's own name for the tuning; the file's key is the longer one.
  if (readout_key == "pointer.track_half_width_px") return "pointer.tracking_half_width_px";
  // Not a key of the file: the readout's tick mask (2 px either side) must stay within
  // 0.4 increments, which a small scale.px_per_incr breaks.
  if (readout_key == "pointer.tick_mask_half_width_px") return "scale.px_per_incr";
  return readout_key;
}

}  // namespace gyrod::config
