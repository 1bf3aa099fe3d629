#pragma once
// gyroctl's subcommands. Each lives in its own <name>_command.cpp and registers itself
// on the app; main.cpp calls every add_*_command. A subcommand that fails throws
// CLI::RuntimeError(exit code) after printing its message to stderr.

#include <CLI/CLI.hpp>

namespace gyrod::tools::gyroctl {

/// `gyroctl north FILE.json [--json]`: calibration constants, gyro north, W.
void add_north_command(CLI::App& app);

// Talking to gyrod over its socket (docs/protocol.md).
/// `gyroctl status [--json]`: what gyrod is doing now.
void add_status_command(CLI::App& app);
/// `gyroctl watch [--lines]`: the live view of the measurement.
void add_watch_command(CLI::App& app);
/// `gyroctl start KIND [metadata]`: starts a measurement.
void add_start_command(CLI::App& app);
/// `gyroctl stop [metadata]`: ends it and prints the result.
void add_stop_command(CLI::App& app);
/// `gyroctl results [--json]`: the finished measurements.
void add_results_command(CLI::App& app);
/// `gyroctl export [ID...] [-o FILE]`: the measurement set for `gyroctl north`.
void add_export_command(CLI::App& app);
/// `gyroctl annotate ID [metadata]`: a note or a forgotten reading, added to a result.
void add_annotate_command(CLI::App& app);
/// `gyroctl target [ID]`: z read from the total station into a gyro measurement.
void add_target_command(CLI::App& app);
/// `gyroctl reading HZ | --import FILE.csv`: circle readings of a tracking run (w1K).
void add_reading_command(CLI::App& app);
/// `gyroctl evaluate SETUP.toml -o SET.json`: a set-up's recordings, evaluated offline.
void add_evaluate_command(CLI::App& app);
/// `gyroctl record FILE [--seconds N]`: a native recording, written by gyrod.
void add_record_command(CLI::App& app);
/// `gyroctl calibrate-scale [IMAGE | --live]`: proposes the [scale] config.
void add_calibrate_scale_command(CLI::App& app);
/// `gyroctl report ID... -o FILE.pdf | --set SET.json`: the measurement protocol.
void add_report_command(CLI::App& app);
/// `gyroctl wait-converged [--timeout S]`: exit 0 when the running measurement converged.
void add_wait_converged_command(CLI::App& app);

}  // namespace gyrod::tools::gyroctl
