#pragma once
// The readout's configuration from [scale] and [pointer]: the one mapping both the
// loader (which checks it with the readout's own rules, so --check-config refuses what
// gyrod would refuse at start, naming file, line and key) and the daemon (which runs
// the readout with it) use.

#include <optional>
#include <string>
#include <string_view>

#include "config/config.hpp"
#include "core/readout/readout_config.hpp"

namespace gyrod::config {

/// [scale] and [pointer] as the readout takes them (the camera's geometry; the `sim`
/// source replaces scale, rows and polarity with the simulated display's).
[[nodiscard]] core::readout::ReadoutConfig readout_settings(const Config& config);

/// The config file's key for a key the readout's checks name, when the two differ.
[[nodiscard]] std::string_view config_key_of_readout_key(std::string_view readout_key);

}  // namespace gyrod::config
