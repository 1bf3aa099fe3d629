// gyroctl reading HZ | --import FILE.csv: the total-station circle readings of a tracking
// run (docs/protocol.md, READING). gyrod stamps a typed reading with its own clock on the
// measurement's time axis, fits w1K and the tracking mean N to the readings (core/fit/
// readings_fit.hpp) and attaches them to the tracking result.
#include <iostream>
#include <memory>

#include "tools/gyroctl/command_support.hpp"
#include "tools/gyroctl/gyrod_client.hpp"
#include "tools/gyroctl/measurement_text.hpp"
#include "tools/gyroctl/readings_csv.hpp"
#include "tools/gyroctl/subcommands.hpp"

namespace gyrod::tools::gyroctl {

namespace {

constexpr std::size_t kReadingsPerRequest = 100;  // well inside socket.max_line_bytes (4096)

struct ReadingOptions {
  std::string socket;
  std::optional<double> hz_gon;
  std::optional<double> t_s;
  std::string id;
  std::string import;
  bool json = false;
};

int run_reading(const ReadingOptions& o) {
  if (o.hz_gon.has_value() == !o.import.empty()) {
    std::cerr << "gyroctl reading: give the circle reading HZ (gon), or --import FILE.csv (see --help)\n";
    return kExitBadInput;
  }
  GyrodClient client(resolve_socket_path(o.socket));
  nlohmann::json reply;
  if (o.hz_gon) {
    nlohmann::json request = {{"class", "READING"}, {"hz", *o.hz_gon}};
    if (o.t_s) request["t"] = *o.t_s;
    if (!o.id.empty()) request["id"] = o.id;
    reply = client.request(request, "MEASUREMENT");
  } else {
    const auto readings = read_readings_csv(o.import);
    if (readings.empty()) {
      std::cerr << "gyroctl reading: " << o.import << " holds no readings\n";
      return kExitBadInput;
    }
    for (std::size_t first = 0; first < readings.size(); first += kReadingsPerRequest) {
      nlohmann::json list = nlohmann::json::array();
      for (std::size_t i = first; i < std::min(readings.size(), first + kReadingsPerRequest); ++i) {
        list.push_back({readings[i].t_s, readings[i].hz_gon});
      }
      nlohmann::json request = {{"class", "READING"}, {"readings", list}};
      if (!o.id.empty()) request["id"] = o.id;
      reply = client.request(request, "MEASUREMENT");
    }
  }
  reply.erase("tag");
  if (o.json) {
    std::cout << reply.dump() << '\n';
  } else {
    std::cout << reply.value("id", "") << ": " << readings_text(reply) << "\n";
  }
  return 0;
}

}  // namespace

void add_reading_command(CLI::App& app) {
  auto o = std::make_shared<ReadingOptions>();
  CLI::App* reading = app.add_subcommand(
      "reading",
      "Enter a total-station circle reading during a tracking run, as you read it: gyrod stamps it with its own\n"
      "clock (a constant delay between reading and Enter does not matter; a varying one is noise the sigma\n"
      "includes), fits the slow swing w1K and the tracking mean N to the readings and attaches them to the\n"
      "tracking result (export: w1k, and the tracking north alpha_s_k). Or import the readings of a finished run\n"
      "from a CSV file t_s,hz_gon (t since the measurement's start). At least 12 readings over one whole swing\n"
      "(about 8 minutes, one every 30-40 s) determine w1K honestly.");
  reading->add_option("HZ", o->hz_gon, "The circle reading, gon")->check(CLI::Range(0.0, 399.99999999));
  reading->add_option("--t", o->t_s, "Its time in s since the measurement's first frame (default: now)");
  reading->add_option("--id", o->id, "The tracking measurement (default: the running one)");
  reading->add_option("--import", o->import, "A CSV file t_s,hz_gon of readings taken earlier");
  add_socket_option(reading, o->socket);
  reading->add_flag("--json", o->json, "Print gyrod's MEASUREMENT record (event annotated) as it came");
  reading->footer(
      "Examples:\n"
      "  gyroctl start tracking --note \"tracking, station 12\"\n"
      "  gyroctl reading 308.6123          # every 30-40 s while tracking; w1k appears from 12 readings on\n"
      "  gyroctl reading 308.9911\n"
      "  gyroctl reading --import tracking-readings.csv --id 20250301-104510-tracking\n"
      "Exit status: 0 taken, 1 gyrod refused (no tracking measurement, a reading at the same time) or cannot be\n"
      "reached, 2 bad arguments or a bad CSV file.");
  reading->callback([o] { exit_with(guarded("reading", [&] { return run_reading(*o); })); });
}

}  // namespace gyrod::tools::gyroctl
