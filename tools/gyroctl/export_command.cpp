// gyroctl export [ID...] [-o FILE]: the measurement set `gyroctl north FILE` reads, built
// by gyrod from its results (docs/protocol.md, EXPORT).
#include <cerrno>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string_view>

#include "core/error.hpp"
#include "tools/gyroctl/command_support.hpp"
#include "tools/gyroctl/export_roles.hpp"
#include "tools/gyroctl/gyrod_client.hpp"
#include "tools/gyroctl/subcommands.hpp"

namespace gyrod::tools::gyroctl {

namespace {

namespace fs = std::filesystem;

struct ExportOptions {
  std::string socket;
  std::vector<std::string> ids;
  ExportRoles roles;
  std::string output;
  bool force = false;
  bool allow_mixed_scale = false;
  bool json = false;
};

int run_export(const ExportOptions& o) {
  GyrodClient client(resolve_socket_path(o.socket));
  nlohmann::json reply;
  try {
    reply = client.request(export_request(o.ids, o.roles, o.allow_mixed_scale), "EXPORT");
  } catch (const GyrodError& e) {
    // An id gyrod does not know is the caller's input, not gyrod's refusal: exit 2.
    if (std::string_view(e.what()).find(": no result with id ") != std::string_view::npos) throw InputError(e.what());
    throw;
  }
  reply.erase("tag");
  if (o.json) {
    std::cout << reply.dump() << '\n';
    return 0;
  }
  write_measurement_set(reply, "gyroctl export", client.version().value("release", ""), o.output, o.force);
  return 0;
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* exp = app.add_subcommand(
      "export",
      "Write the measurement set for `gyroctl north` from gyrod's results: t_m, w1t from the tape-zero result; u1,\n"
      "u2, alpha_s1, alpha_s2, w1, w2 from the two gyro results at settings (gyro results without z); w1k, w2k and\n"
      "the tracking north alpha_s_k, u_k from the tracking result; u, alpha_s, z from the azimuth result (the gyro\n"
      "result with z); latitude and scale sign as stored with the results. List the ids to use (their roles follow\n"
      "from kind and z) or name roles; any role left open takes gyrod's latest suitable result. A result that is\n"
      "not converged, was recovered after a crash or lacks what its role needs is refused with the reason unless\n"
      "its role is named (--gyro1 ID ...): then it is used and marked in the set. One result never fills two roles;\n"
      "results from different latitudes or [scale] settings do not make a set.");
  exp->add_option("ID", o->ids, "Result ids (gyroctl results lists them)");
  exp->add_option("--tape-zero", o->roles.tape_zero, "The tape-zero result for t_m");
  exp->add_option("--gyro1", o->roles.gyro1, "The gyro result at the first setting (u1, alpha_s1)");
  exp->add_option("--gyro2", o->roles.gyro2, "The gyro result at the second setting (u2, alpha_s2)");
  exp->add_option("--tracking", o->roles.tracking, "The tracking result (w1k, w2k)");
  exp->add_option("--azimuth", o->roles.azimuth, "The gyro result with z for the azimuth (u, alpha_s, z)");
  exp->add_option("-o,--output", o->output, "Write the set to FILE (default: stdout); an existing file needs --force");
  exp->add_flag("--force", o->force, "Replace an existing FILE");
  exp->add_flag("--allow-mixed-scale", o->allow_mixed_scale,
                "Accept results read with different [scale] settings (each calibrated on its own display image)");
  add_socket_option(exp, o->socket);
  exp->add_flag("--json", o->json, "Print gyrod's EXPORT record as it came (set, sources, missing)");
  exp->footer(
      "Examples:\n"
      "  gyroctl export -o site12.json                       # the latest suitable results\n"
      "  gyroctl export 20250301-091002-tape-zero 20250301-093015-gyro 20250301-101502-gyro -o site12.json\n"
      "  gyroctl export --azimuth 20250301-111502-gyro -o site12.json\n"
      "  gyroctl export --gyro2 20250301-101502-gyro -o site12.json    # use it although it is not converged\n"
      "  gyroctl north site12.json\n"
      "Exit status: 0 written, 1 gyrod refused or cannot be reached, 2 bad id or FILE.");
  exp->callback([o] { exit_with(guarded("export", [&] { return run_export(*o); })); });
}

}  // namespace gyrod::tools::gyroctl
