// gyroctl start KIND [metadata]: starts a measurement (docs/protocol.md, START).
#include <iostream>
#include <memory>

#include "tools/gyroctl/command_support.hpp"
#include "tools/gyroctl/gyrod_client.hpp"
#include "tools/gyroctl/measurement_text.hpp"
#include "tools/gyroctl/subcommands.hpp"

namespace gyrod::tools::gyroctl {

namespace {

struct StartOptions {
  std::string socket;
  std::string kind;
  MetadataOptions metadata;
  bool json = false;
};

int run_start(const StartOptions& o) {
  GyrodClient client(resolve_socket_path(o.socket));
  nlohmann::json request = {{"class", "START"}, {"kind", o.kind}};
  add_metadata(o.metadata, request);
  nlohmann::json reply = client.request(request, "MEASUREMENT");
  reply.erase("tag");
  if (o.json) {
    std::cout << reply.dump() << '\n';
  } else {
    std::cout << started_text(reply) << "watch it: gyroctl watch; end it: gyroctl stop\n";
  }
  return 0;
}

}  // namespace

void add_start_command(CLI::App& app) {
  auto o = std::make_shared<StartOptions>();
  CLI::App* start = app.add_subcommand(
      "start",
      "Start a measurement: tape-zero (gyro not spinning), gyro (spinning, free) or tracking (the scale kept\n"
      "on the pointer). The readings of the total station go with it; they can be added later with stop.");
  start->add_option("KIND", o->kind, "tape-zero, gyro or tracking")
      ->required()
      ->check(CLI::IsMember({"tape-zero", "gyro", "tracking"}));
  add_metadata_options(start, o->metadata);
  add_socket_option(start, o->socket);
  start->add_flag("--json", o->json, "Print gyrod's MEASUREMENT record as it came");
  start->footer(
      "Examples:\n"
      "  gyroctl start tape-zero\n"
      "  gyroctl start gyro --alpha-s 307.2000 --note \"setting 1\"\n"
      "  gyroctl start gyro --alpha-s 307.0010 --alpha-s-sigma 0.0005\n"
      "  gyroctl start gyro --alpha-s 307.0987 --z 42.3456        # the azimuth measurement\n"
      "Exit status: 0 started, 1 gyrod refused (e.g. a measurement is running: gyroctl stop) or cannot be reached.");
  start->callback([o] { exit_with(guarded("start", [&] { return run_start(*o); })); });
}

}  // namespace gyrod::tools::gyroctl
