// gyroctl stop [metadata]: ends the running measurement (docs/protocol.md, STOP).
#include <iostream>
#include <memory>

#include "tools/gyroctl/command_support.hpp"
#include "tools/gyroctl/gyrod_client.hpp"
#include "tools/gyroctl/measurement_text.hpp"
#include "tools/gyroctl/subcommands.hpp"

namespace gyrod::tools::gyroctl {

namespace {

struct StopOptions {
  std::string socket;
  MetadataOptions metadata;
  bool json = false;
};

int run_stop(const StopOptions& o) {
  GyrodClient client(resolve_socket_path(o.socket));
  nlohmann::json request = {{"class", "STOP"}};
  add_metadata(o.metadata, request);
  // The final fit may refit the whole measurement in batch: allow it time.
  nlohmann::json reply = client.request(request, "SUMMARY", std::chrono::seconds(60));
  reply.erase("tag");
  if (o.json) {
    std::cout << reply.dump() << '\n';
  } else {
    std::cout << summary_text(reply) << "list results: gyroctl results; for north: gyroctl export -o set.json\n";
  }
  return 0;
}

}  // namespace

void add_stop_command(CLI::App& app) {
  auto o = std::make_shared<StopOptions>();
  CLI::App* stop = app.add_subcommand(
      "stop",
      "End the running measurement and print its result (mean ± sigma, frequency, period). Metadata given\n"
      "here is added to the measurement's (e.g. the total-station reading taken at the end).");
  add_metadata_options(stop, o->metadata);
  add_socket_option(stop, o->socket);
  stop->add_flag("--json", o->json, "Print gyrod's SUMMARY record as it came");
  stop->footer(
      "Examples:\n"
      "  gyroctl stop\n"
      "  gyroctl stop --alpha-s 307.2000 --note \"pointer steady\"\n"
      "  gyroctl stop --w1k 0.01330603 --w1k-sigma 1.3e-7      # tracking: w1K from the station readings\n"
      "Exit status: 0 stopped, 1 gyrod refused (no measurement running) or cannot be reached.");
  stop->callback([o] { exit_with(guarded("stop", [&] { return run_stop(*o); })); });
}

}  // namespace gyrod::tools::gyroctl
