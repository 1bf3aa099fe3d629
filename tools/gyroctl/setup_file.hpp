#pragma once
// The set file of `gyroctl evaluate` (docs/gyroctl.md, "evaluate"): one set-up's
// recordings and what the surveyor wrote down beside them, in TOML:
//
//   latitude_deg = 50.92                 # the site (else the config's [site])
//   [scale]                              # for every measurement (else the config's, or
//   zero_px = 160.0                      #   what a native recording was made with)
//   px_per_incr = 7.8125
//   [[measurement]]
//   source = "gyro1"                     # native recording, image-sequence directory or video file
//   kind = "gyro"                        # tape-zero | gyro | tracking
//   alpha_s = 307.2                      # gon (with alpha_s_sigma, z, z_sigma, w1k, w1k_sigma)
//   note = "setting 1"
//   [[measurement]]
//   source = "tracking.mp4"
//   kind = "tracking"
//   readings = "tracking-readings.csv"   # t_s,hz_gon: the circle readings during the run
//   [measurement.pointer]                # scale and pointer settings of this entry only
//   rows = [60, 110]
//
// Paths are relative to the set file. Read strictly: an unknown key (with the nearest
// known one), a wrong type or a missing source or kind is an InputError naming the file,
// the entry and the key.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "daemon/records.hpp"

namespace gyrod::tools::gyroctl {

struct SetupEntry {
  std::filesystem::path source;          ///< resolved: relative to the set file
  config::Config config;                 ///< the base config with the set's and the entry's [scale], [pointer]
  daemon::MeasurementMetadata metadata;  ///< alpha_s, z, w1k, the note, the circle readings
  std::filesystem::path readings;        ///< the readings CSV (resolved), if any
  std::optional<std::string> role;       ///< named explicitly for this role (tape_zero, gyro1, ...)
  std::string label;                     ///< "measurement[2] (gyro1)" for messages
};

struct Setup {
  std::filesystem::path file;
  std::optional<std::filesystem::path> config_file;      ///< `config`, resolved
  std::optional<std::filesystem::path> state_directory;  ///< `state_directory`, resolved
  bool allow_mixed_scale = false;
  std::vector<SetupEntry> entries;
};

/// Reads `file`. The entries start from `base` (gyroctl evaluate --config), else from the
/// set's `config` file, else from the built-in defaults; then a native recording's own
/// [scale] and [pointer] (what it was measured with), then the set's, then the entry's.
[[nodiscard]] Setup read_setup_file(const std::filesystem::path& file, const std::optional<config::Config>& base);

}  // namespace gyrod::tools::gyroctl
