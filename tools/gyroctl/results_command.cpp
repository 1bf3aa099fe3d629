// gyroctl results [--last N] [--id ID] [--json]: the finished measurements
// (docs/protocol.md, RESULTS).
#include <iostream>
#include <memory>
#include <optional>

#include "tools/gyroctl/command_support.hpp"
#include "tools/gyroctl/gyrod_client.hpp"
#include "tools/gyroctl/results_table.hpp"
#include "tools/gyroctl/subcommands.hpp"

namespace gyrod::tools::gyroctl {

namespace {

struct ResultsOptions {
  std::string socket;
  std::optional<std::int64_t> last;
  std::string id;
  bool json = false;
};

int run_results(const ResultsOptions& o) {
  GyrodClient client(resolve_socket_path(o.socket));
  nlohmann::json request = {{"class", "RESULTS"}};
  if (o.last) request["last"] = *o.last;
  if (!o.id.empty()) request["id"] = o.id;
  const nlohmann::json reply = client.request(request, "RESULTS");
  const nlohmann::json& results = reply.at("results");
  if (o.json) {
    std::cout << results.dump(2) << '\n';
  } else {
    std::cout << results_table(results);
  }
  return 0;
}

}  // namespace

void add_results_command(CLI::App& app) {
  auto o = std::make_shared<ResultsOptions>();
  CLI::App* results = app.add_subcommand(
      "results",
      "The finished measurements gyrod keeps (they survive restarts), oldest first: id, kind, how it\n"
      "ended, duration, frames, mean ± sigma, period, the total-station readings and the note.");
  results->add_option("--last", o->last, "Only the last N")->check(CLI::PositiveNumber);
  results->add_option("--id", o->id, "Only the measurement with this id");
  add_socket_option(results, o->socket);
  results->add_flag("--json", o->json, "Print the results as a JSON array (each as gyrod's SUMMARY, docs/protocol.md)");
  results->footer(
      "Examples:\n"
      "  gyroctl results\n"
      "  gyroctl results --last 3\n"
      "  gyroctl results --json | jq '.[] | {id, mean, mean_sigma}'\n"
      "Exit status: 0 done, 1 gyrod refused (unknown id) or cannot be reached.");
  results->callback([o] { exit_with(guarded("results", [&] { return run_results(*o); })); });
}

}  // namespace gyrod::tools::gyroctl
