// gyroctl: the surveyor's and admin's client of gyrod. One subcommand per task; see
// `gyroctl --help` and `gyroctl <subcommand> --help`.
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "daemon/protocol.hpp"
#include "tools/gyroctl/subcommands.hpp"
#include "tools/gyroctl/usage_hints.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "gyroctl: the client of gyrod, the gyro display reader.\n"
      "  gyroctl watch                    the live view: position, mean ± sigma, period, \"you may stop\"\n"
      "  gyroctl status                   what gyrod is doing (source, fps, frames lost, journal, fit)\n"
      "  gyroctl start gyro --alpha-s 307.2   start a measurement (tape-zero, gyro, tracking)\n"
      "  gyroctl stop                     end it and print its result\n"
      "  gyroctl reading 308.6123         tracking: a circle reading, as you read it (w1K from them)\n"
      "  gyroctl annotate ID --note TEXT  add a note or a forgotten reading to a result\n"
      "  gyroctl results                  the finished measurements\n"
      "  gyroctl export -o set.json       the measurement set for gyroctl north\n"
      "  gyroctl evaluate setup.toml -o set.json   evaluate a set-up's recordings in the office\n"
      "  gyroctl north set.json           calibration constants, gyro north and azimuth with sigmas\n"
      "  gyroctl record check.gyrodrec --seconds 60   record the camera's frames for a replay\n"
      "  gyroctl calibrate-scale --live   propose the [scale] config from the current frame\n"
      "  gyroctl report ID -o ID.pdf      the measurement protocol: plots, parameters, metadata (PDF)\n"
      "  gyroctl wait-converged --timeout 900   for scripts: exit 0 once \"you may stop\"\n"
      "  gyroctl <subcommand> --help      what a subcommand does and takes, with examples\n"
      "gyrod's socket: --socket PATH on each subcommand, or $GYROD_SOCKET (default /run/gyrod/gyrod.sock).\n"
      "Exit status: 0 done, 1 gyrod refused or cannot be reached, 2 bad arguments or input. docs/gyroctl.md"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gyroctl " + std::string(gyrod::daemon::kRelease) + " (protocol " +
                                        std::to_string(gyrod::daemon::kProtoMajor) + "." +
                                        std::to_string(gyrod::daemon::kProtoMinor) + ")");
  gyrod::tools::gyroctl::add_watch_command(app);
  gyrod::tools::gyroctl::add_status_command(app);
  gyrod::tools::gyroctl::add_start_command(app);
  gyrod::tools::gyroctl::add_stop_command(app);
  gyrod::tools::gyroctl::add_annotate_command(app);
  gyrod::tools::gyroctl::add_target_command(app);
  gyrod::tools::gyroctl::add_reading_command(app);
  gyrod::tools::gyroctl::add_results_command(app);
  gyrod::tools::gyroctl::add_export_command(app);
  gyrod::tools::gyroctl::add_north_command(app);
  gyrod::tools::gyroctl::add_evaluate_command(app);
  gyrod::tools::gyroctl::add_record_command(app);
  gyrod::tools::gyroctl::add_calibrate_scale_command(app);
  gyrod::tools::gyroctl::add_report_command(app);
  gyrod::tools::gyroctl::add_wait_converged_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a subcommand ran and failed: it has said why
  } catch (const CLI::ParseError& e) {
    // Bad arguments: exit 2 like other bad input (CLI11's own codes are 100+), with the
    // subcommand's help named so that its examples are one command away, and "did you
    // mean" for a near miss of whatever subcommands and options are registered.
    const std::string hints =
        gyrod::tools::gyroctl::usage_hints(app, std::vector<std::string>(argv + 1, argv + argc), e.what());
    std::string command = "gyroctl";
    for (const CLI::App* sub = &app; !sub->get_subcommands().empty();) {
      sub = sub->get_subcommands().front();
      command += " " + sub->get_name();
    }
    if (command == "gyroctl" && argc > 1 && argv[1][0] != '-') {
      std::cerr << (hints.empty() ? "gyroctl: no subcommand '" + std::string(argv[1]) + "'\n" : hints)
                << "The subcommands: gyroctl --help\n";
      return 2;
    }
    std::cerr << "gyroctl: " << e.what() << '\n' << hints << "Usage and examples: " << command << " --help\n";
    return 2;
  }
  return 0;
}
