// gyroctl annotate ID [metadata]: adds to a result's (or the running measurement's)
// metadata (docs/protocol.md, ANNOTATE). Notes are appended with their time, never
// replaced; alpha_s, z and w1k given again correct the earlier value.
#include <iostream>
#include <memory>

#include "tools/gyroctl/command_support.hpp"
#include "tools/gyroctl/gyrod_client.hpp"
#include "tools/gyroctl/measurement_text.hpp"
#include "tools/gyroctl/subcommands.hpp"

namespace gyrod::tools::gyroctl {

namespace {

struct AnnotateOptions {
  std::string socket;
  std::string id;
  MetadataOptions metadata;
  bool json = false;
};

int run_annotate(const AnnotateOptions& o) {
  nlohmann::json request = {{"class", "ANNOTATE"}, {"id", o.id}};
  add_metadata(o.metadata, request);
  if (request.size() == 2) {
    std::cerr << "gyroctl annotate: nothing to add: give --note, --alpha-s, --z or --w1k (see --help)\n";
    return kExitBadInput;
  }
  GyrodClient client(resolve_socket_path(o.socket));
  nlohmann::json reply = client.request(request, "MEASUREMENT");
  reply.erase("tag");
  if (o.json) {
    std::cout << reply.dump() << '\n';
  } else {
    std::cout << "annotated " << reply.value("id", o.id) << " (" << reply.value("kind", "")
              << "): " << metadata_text(reply) << "\n";
  }
  return 0;
}

}  // namespace

void add_annotate_command(CLI::App& app) {
  auto o = std::make_shared<AnnotateOptions>();
  CLI::App* annotate = app.add_subcommand(
      "annotate",
      "Add to a measurement's metadata, finished or running: a note (appended with gyrod's time, never\n"
      "replacing the earlier ones), or a total-station reading forgotten at start or stop (alpha_s, z, w1k:\n"
      "given again, they correct the earlier value). The journal keeps every change.");
  annotate->add_option("ID", o->id, "The result's id (gyroctl results lists them)")->required();
  add_metadata_options(annotate, o->metadata);
  add_socket_option(annotate, o->socket);
  annotate->add_flag("--json", o->json, "Print gyrod's MEASUREMENT record (event annotated) as it came");
  annotate->footer(
      "Examples:\n"
      "  gyroctl annotate 20250301-101502-gyro --note \"wind from the shaft, pointer restless\"\n"
      "  gyroctl annotate 20250301-111502-gyro --z 42.3456            # the target reading, taken after stop\n"
      "  gyroctl annotate 20250301-093015-gyro --alpha-s 307.2000     # corrects a mistyped alpha_s\n"
      "Exit status: 0 annotated, 1 gyrod refused (unknown id, too many notes) or cannot be reached, 2 bad arguments.");
  annotate->callback([o] { exit_with(guarded("annotate", [&] { return run_annotate(*o); })); });
}

}  // namespace gyrod::tools::gyroctl
