#pragma once
// Reads gyrod's TOML config file strictly: an unknown key, a value of the wrong type or
// out of range, or a TOML syntax error is an InputError whose message names the file,
// line, column and key and says what to write instead. All problems of a file are
// reported at once (one per line), except a syntax error, which stops the parse.

#include <filesystem>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "config/config.hpp"

namespace gyrod::config {

/// Parses `text`; `source_name` (usually the file path) prefixes every message.
[[nodiscard]] Config parse_config(std::string_view text, std::string_view source_name);

/// Reads and parses a file; an unreadable file is an InputError naming the path.
[[nodiscard]] Config load_config_file(const std::filesystem::path& path);

/// Applies the [scale] and [pointer] sub-tables of `owner` (e.g. an entry of a set file
/// for `gyroctl evaluate`) onto `config`, with the same keys, checks and messages as the
/// config file's sections: keys left out keep their value. `owner_name` prefixes the keys
/// in messages ("measurement[2]"); `source_name` is the file. Throws InputError listing
/// every problem.
void apply_display_sections(const toml::table& owner, std::string_view owner_name, std::string_view source_name,
                            Config& config);

/// Every key the loader knows, as "section.key" (e.g. "scale.px_per_incr",
/// "fit.gyro.omega_rad_s"): the example file and docs/config.md list each of them.
[[nodiscard]] std::vector<std::string> known_keys();

}  // namespace gyrod::config
