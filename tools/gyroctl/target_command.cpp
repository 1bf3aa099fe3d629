// gyroctl target [ID]: gyrod reads z (the circle pointed at the target) from the total
// station, several readings averaged, into the running or latest gyro measurement
// (docs/protocol.md, TARGET; docs/total-station.md). Without a total station the value
// is typed instead: gyroctl annotate ID --z GON.
#include <iostream>
#include <memory>

#include "tools/gyroctl/command_support.hpp"
#include "tools/gyroctl/gyrod_client.hpp"
#include "tools/gyroctl/measurement_text.hpp"
#include "tools/gyroctl/subcommands.hpp"

namespace gyrod::tools::gyroctl {

namespace {

struct TargetOptions {
  std::string socket;
  std::string id;
  bool json = false;
};

int run_target(const TargetOptions& o) {
  nlohmann::json request = {{"class", "TARGET"}};
  if (!o.id.empty()) request["id"] = o.id;
  GyrodClient client(resolve_socket_path(o.socket));
  // Several readings, each up to a reply timeout and its retries on a slow link.
  nlohmann::json reply = client.request(request, "MEASUREMENT", std::chrono::seconds(60));
  reply.erase("tag");
  if (o.json) {
    std::cout << reply.dump() << '\n';
  } else {
    std::cout << "z read into " << reply.value("id", o.id) << " (" << reply.value("kind", "")
              << "): " << metadata_text(reply) << "\n";
  }
  return 0;
}

}  // namespace

void add_target_command(CLI::App& app) {
  auto o = std::make_shared<TargetOptions>();
  CLI::App* target = app.add_subcommand(
      "target",
      "Point the telescope at the target, then run this: gyrod reads the horizontal circle from the\n"
      "total station ([total_station] in gyrod's config), averages several readings and stores them as z,\n"
      "with its sigma, in the running gyro measurement (or the latest one when none runs). A z typed\n"
      "later with gyroctl annotate --z corrects it.");
  target->add_option("ID", o->id, "Another gyro result's id (gyroctl results lists them)");
  add_socket_option(target, o->socket);
  target->add_flag("--json", o->json, "Print gyrod's MEASUREMENT record (event annotated) as it came");
  target->footer(
      "Examples:\n"
      "  gyroctl target                              # the running (or latest) gyro measurement\n"
      "  gyroctl target 20250301-111502-gyro\n"
      "Without a total station: gyroctl annotate ID --z 42.3456\n"
      "Exit status: 0 read, 1 gyrod refused (no total station, link down, not a gyro measurement) or cannot be\n"
      "reached, 2 bad arguments.");
  target->callback([o] { exit_with(guarded("target", [&] { return run_target(*o); })); });
}

}  // namespace gyrod::tools::gyroctl
