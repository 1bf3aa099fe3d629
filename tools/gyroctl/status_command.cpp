// gyroctl status [--json]: what gyrod is doing now (docs/protocol.md, STATUS).
#include <iostream>
#include <memory>

#include "tools/gyroctl/command_support.hpp"
#include "tools/gyroctl/gyrod_client.hpp"
#include "tools/gyroctl/status_view.hpp"
#include "tools/gyroctl/subcommands.hpp"

namespace gyrod::tools::gyroctl {

namespace {

struct StatusOptions {
  std::string socket;
  bool json = false;
};

int run_status(const StatusOptions& o) {
  GyrodClient client(resolve_socket_path(o.socket));
  const nlohmann::json status = client.request({{"class", "STATUS"}}, "STATUS");
  if (o.json) {
    nlohmann::json raw = status;
    raw.erase("tag");
    std::cout << raw.dump() << '\n';
  } else {
    std::cout << status_text(status, client.path());
  }
  return 0;
}

}  // namespace

void add_status_command(CLI::App& app) {
  auto o = std::make_shared<StatusOptions>();
  CLI::App* status = app.add_subcommand(
      "status",
      "What gyrod is doing now: its source and state, fps, frames lost, clients, the journal, and the\n"
      "running measurement with its fit (position, mean ± sigma, frequency, time to the target sigma).");
  add_socket_option(status, o->socket);
  status->add_flag("--json", o->json, "Print gyrod's STATUS record as it came, one JSON line (docs/protocol.md)");
  status->footer(
      "Examples:\n"
      "  gyroctl status\n"
      "  gyroctl status --json | jq .fps\n"
      "  gyroctl status --socket /run/gyrod/gyrod.sock\n"
      "Exit status: 0 done, 1 gyrod cannot be reached (the message says why and what to do).");
  status->callback([o] { exit_with(guarded("status", [&] { return run_status(*o); })); });
}

}  // namespace gyrod::tools::gyroctl
