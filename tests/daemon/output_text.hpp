#pragma once
// Reading what gyrod wrote, for tests: a file's whole text (its stdout and stderr
// captures, the LED file, a journal), the last line of a text, NDJSON records.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gyrod::daemon::testing {

/// The file's bytes; empty if it does not exist (yet).
[[nodiscard]] std::string read_file(const std::string& path);

/// The last non-empty line of `text`, without its newline; empty if there is none.
[[nodiscard]] std::string last_line(const std::string& text);

/// One record per line; throws nlohmann::json::parse_error on a line that is not JSON
/// (a test that meets one fails, naming it).
[[nodiscard]] std::vector<nlohmann::json> parse_ndjson(const std::string& text);

}  // namespace gyrod::daemon::testing
