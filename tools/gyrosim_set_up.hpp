#pragma once
// gyrosim --set-up DIR: renders a simulated set-up (sim/set_up.hpp) to disk: one
// image-sequence directory per measurement (docs/image-sequence.md, with truth.csv and
// sim.json as gyrosim writes them), the circle readings of the tracking run, the set
// file of `gyroctl evaluate` and the truth.

#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "capture/image_sequence_format.hpp"
#include "sim/set_up.hpp"

namespace gyrod::tools {

/// Writes DIR/{tape-zero,gyro1,gyro2,tracking,azimuth}/, DIR/tracking-readings.csv,
/// DIR/setup.toml and DIR/truth.json; refuses (InputError) a DIR that holds a set-up.
/// Returns truth.json.
nlohmann::json write_set_up(const sim::SetUpSpec& spec, const std::filesystem::path& directory,
                            capture::image_sequence::ImageFormat format, int jpeg_quality,
                            const std::function<void(const std::string&)>& progress = {});

}  // namespace gyrod::tools
