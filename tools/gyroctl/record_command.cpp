// gyroctl record FILE [--seconds N | --frames N] [--start KIND]: a native recording of
// the frames gyrod processes, written by gyrod into its state directory
// (docs/protocol.md, RECORD; docs/recording-format.md), for a later gyrod --replay.
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "core/error.hpp"
#include "tools/gyroctl/command_support.hpp"
#include "tools/gyroctl/gyrod_client.hpp"
#include "tools/gyroctl/interrupt_signals.hpp"
#include "tools/gyroctl/measurement_text.hpp"
#include "tools/gyroctl/subcommands.hpp"
#include "tools/gyroctl/text_format.hpp"

namespace gyrod::tools::gyroctl {

namespace {

using nlohmann::json;

struct RecordOptions {
  std::string socket;
  std::string file;
  std::optional<double> seconds;
  std::optional<std::int64_t> frames;
  std::string start;
  MetadataOptions metadata;
  bool stop = false;
  bool json = false;
};

std::string megabytes(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MB", bytes / 1e6);
  return text;
}

// What a finished recording's RECORDING record says, for people. Returns the exit status.
int report_ended(const json& r, bool as_json) {
  if (as_json) {
    json raw = r;
    raw.erase("tag");
    std::cout << raw.dump() << '\n';
  } else {
    const std::string path = r.value("path", "");
    std::cout << "recorded " << r.value("frames", 0) << " frames";
    if (r.contains("t")) std::cout << " (" << duration_text(r.at("t").get<double>());
    std::cout << (r.contains("t") ? ", " : " (") << megabytes(r.value("bytes", 0.0)) << ") to " << path
              << "; ended: " << r.value("end", "") << '\n';
    if (r.contains("message")) std::cout << "gyrod: " << r.at("message").get<std::string>() << '\n';
    if (r.value("dropped", 0) > 0) {
      std::cout << "warning: " << r.value("dropped", 0)
                << " frames were not recorded because the disk could not keep up: a replay will not reproduce "
                   "the live readout exactly\n";
    }
    std::cout << "replay it: gyrod --config /etc/gyrod/gyrod.toml --replay " << path << " --speed max --stdout\n";
  }
  return r.value("end", "") == "error" ? kExitFailure : 0;
}

int run_stop(const RecordOptions& o) {
  GyrodClient client(resolve_socket_path(o.socket));
  const json ended = client.request({{"class", "RECORD"}, {"enable", false}}, "RECORDING", std::chrono::seconds(30));
  return report_ended(ended, o.json);
}

int run_record(const RecordOptions& o) {
  if (o.stop) return run_stop(o);
  if (o.file.find('/') != std::string::npos) {
    throw InputError("FILE " + o.file +
                     ": gyrod writes recordings into its state directory (STATE/recordings, printed when it "
                     "starts); give a file name only, e.g. gyroctl record mount-check.gyrodrec");
  }
  InterruptSignals signals;
  GyrodClient client(resolve_socket_path(o.socket));
  client.set_interrupt_fd(signals.fd());
  json request = {{"class", "RECORD"}, {"file", o.file}};
  if (o.seconds) request["seconds"] = *o.seconds;
  if (o.frames) request["frames"] = *o.frames;
  if (!o.start.empty()) {
    request["start"] = o.start;
    add_metadata(o.metadata, request);
  }
  std::string measurement;
  const auto show = [&](const json& r) {
    const std::string cls = r.value("class", "");
    if (cls == "MEASUREMENT" && r.value("event", "") == "started") {
      measurement = r.value("id", "");
      if (!o.json) std::cout << started_text(r);
    } else if (cls == "SUMMARY" && !measurement.empty() && r.value("id", "") == measurement && !o.json) {
      std::cout << summary_text(r);
    }
  };
  const json started = client.request(request, "RECORDING", std::chrono::seconds(10), show);
  const std::string tag = started.value("tag", "");
  if (o.json) {
    json raw = started;
    raw.erase("tag");
    std::cout << raw.dump() << '\n';
  } else {
    std::cout << "recording to " << started.value("path", "") << " ("
              << (o.seconds || o.frames ? "until the limit or Ctrl-C" : "until Ctrl-C") << ")\n";
  }
  std::cout.flush();
  bool stop_sent = false;
  for (;;) {
    json r;
    switch (client.read(r, std::chrono::seconds(1))) {
      case GyrodClient::Read::timeout:
        continue;
      case GyrodClient::Read::closed:
        throw SystemError("gyrod went away during the recording (it stopped or restarted: systemctl status gyrod); " +
                              started.value("path", "") + " holds the frames written until then",
                          ECONNRESET);
      case GyrodClient::Read::interrupted:
        signals.take();
        if (stop_sent) {
          std::cerr << "gyroctl record: not waiting any longer; if gyrod still records, stop it with "
                       "gyroctl record --stop\n";
          return kExitFailure;
        }
        client.send({{"class", "RECORD"}, {"enable", false}, {"tag", client.next_tag()}});
        stop_sent = true;
        continue;
      case GyrodClient::Read::record:
        break;
    }
    const std::string cls = r.value("class", "");
    if (cls == "RECORDING" && r.value("event", "") == "ended" && r.value("path", "") == started.value("path", "")) {
      // The SUMMARY of a measurement begun with the recording comes just before.
      return report_ended(r, o.json);
    }
    if (cls == "ERROR" && r.value("tag", "") != tag) {
      std::cerr << "gyroctl record: gyrod: " << r.value("message", "") << '\n';
      continue;
    }
    show(r);
  }
}

}  // namespace

void add_record_command(CLI::App& app) {
  auto o = std::make_shared<RecordOptions>();
  CLI::App* record = app.add_subcommand(
      "record",
      "Record the frames gyrod processes, as the camera delivered them, into a native recording (.gyrodrec) for a\n"
      "later `gyrod --replay FILE`. gyrod writes it (it owns the camera) into its state directory,\n"
      "STATE/recordings/FILE; the path is printed. Recording never slows the measurement: if the disk falls\n"
      "behind, frames are left out of the file and counted. With --start a measurement begins with the first\n"
      "recorded frame and ends with the last: a replay of the file then reproduces it bit for bit.");
  record->add_option("FILE", o->file, "File name (no directory), e.g. mount-check.gyrodrec");
  auto* seconds =
      record->add_option("--seconds", o->seconds, "Stop with the first frame N s (camera time) after the first one");
  seconds->check(CLI::PositiveNumber);
  record->add_option("--frames", o->frames, "Stop after N frames")->check(CLI::PositiveNumber);
  auto* start = record->add_option("--start", o->start,
                                   "Begin a measurement of this kind (tape-zero, gyro, tracking) with the recording");
  start->check(CLI::IsMember({"tape-zero", "gyro", "tracking"}));
  add_metadata_options(record, o->metadata);
  auto* stop = record->add_flag("--stop", o->stop, "Stop the recording gyrod is making (e.g. from another terminal)");
  stop->excludes(seconds)->excludes(start);
  add_socket_option(record, o->socket);
  record->add_flag("--json", o->json, "Print gyrod's RECORDING records as they come");
  record->footer(
      "Examples:\n"
      "  gyroctl record mount-check.gyrodrec --seconds 60\n"
      "  gyroctl record station12-setting1 --start gyro --alpha-s 307.2 --seconds 900\n"
      "  gyroctl record field-test.gyrodrec                 # until Ctrl-C\n"
      "  gyroctl record --stop\n"
      "Exit status: 0 recorded, 1 gyrod refused, failed to write or cannot be reached, 2 bad FILE.");
  record->callback([o] {
    if (!o->stop && o->file.empty()) throw CLI::RequiredError("FILE");
    exit_with(guarded("record", [&] { return run_record(*o); }));
  });
}

}  // namespace gyrod::tools::gyroctl
