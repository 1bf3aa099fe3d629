#pragma once
// `gyroctl status` for people: gyrod's STATUS record as one screen an admin or a
// surveyor reads at a glance, problems first in words (camera gone, journal failing).

#include <string>

#include <nlohmann/json.hpp>

namespace gyrod::tools::gyroctl {

/// The screen, lines ended by '\n'. `socket` is where it came from.
[[nodiscard]] std::string status_text(const nlohmann::json& status, const std::string& socket);

}  // namespace gyrod::tools::gyroctl
