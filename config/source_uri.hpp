#pragma once
// The textual forms of a frame source and of a pacing, shared by the config file
// ([source] uri, speed) and the command line (--replay, --speed).

#include <string_view>

#include "config/config.hpp"

namespace gyrod::config {

/// "sim", "v4l2:/dev/video0", a bare "/dev/..." device path (e.g. /dev/v4l/by-id/...),
/// or "replay:PATH". Throws InputError naming the accepted forms.
[[nodiscard]] SourceConfig parse_source_uri(std::string_view text);

/// "realtime", "max", or a speed-up factor: "10", "2.5", "10x" (0 < factor <= 1000).
/// Throws InputError naming the accepted forms.
[[nodiscard]] Pacing parse_pacing(std::string_view text);

/// A factor as given in a TOML number; throws InputError if out of (0, 1000].
[[nodiscard]] Pacing pacing_factor(double factor);

/// The inverse of parse_source_uri.
[[nodiscard]] std::string to_uri(const SourceConfig& source);

}  // namespace gyrod::config
