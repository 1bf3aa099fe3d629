// gyroctl: the surveyor's and admin's client of gyrod. One subcommand per task; see
// `gyroctl --help` and `gyroctl <subcommand> --help`.
#include <CLI/CLI.hpp>

#include "tools/gyroctl/subcommands.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "gyroctl: the client of gyrod, the gyro display reader.\n"
      "  gyroctl north FILE.json          calibration constants, gyro north and azimuth with sigmas\n"
      "  gyroctl <subcommand> --help      what a subcommand does and takes"};
  app.require_subcommand(1);
  gyrod::tools::gyroctl::add_north_command(app);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
