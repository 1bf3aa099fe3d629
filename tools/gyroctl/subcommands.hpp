#pragma once
// gyroctl's subcommands. Each lives in its own <name>_command.cpp and registers itself
// on the app; main.cpp calls every add_*_command. A subcommand that fails throws
// CLI::RuntimeError(exit code) after printing its message to stderr.

#include <CLI/CLI.hpp>

namespace gyrod::tools::gyroctl {

/// `gyroctl north FILE.json [--json]`: calibration constants, gyro north, W (issue 5).
void add_north_command(CLI::App& app);

}  // namespace gyrod::tools::gyroctl
