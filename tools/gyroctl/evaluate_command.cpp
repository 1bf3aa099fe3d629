// gyroctl evaluate SETUP.toml -o SET.json: a whole set-up's recordings (native
// recordings, image-sequence directories, video files), described by a set file, through
// gyrod's own pipeline into the results store, and the measurement set for gyroctl north
// (docs/gyroctl.md, "evaluate"). No gyrod needs to run.
#include <cerrno>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <sys/stat.h>
#include <unistd.h>

#include "config/config_loader.hpp"
#include "core/error.hpp"
#include "daemon/json_writer.hpp"
#include "daemon/log.hpp"
#include "daemon/measurement_set.hpp"
#include "daemon/protocol.hpp"
#include "daemon/record_serializer.hpp"
#include "tools/gyroctl/command_support.hpp"
#include "tools/gyroctl/export_roles.hpp"
#include "tools/gyroctl/measurement_text.hpp"
#include "tools/gyroctl/offline_evaluation.hpp"
#include "tools/gyroctl/setup_file.hpp"
#include "tools/gyroctl/subcommands.hpp"

namespace gyrod::tools::gyroctl {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct EvaluateOptions {
  std::string setup;
  std::string output;
  std::string config;
  std::string state_directory;
  bool force = false;
  bool allow_mixed_scale = false;
  bool quiet = false;
  bool verbose = false;
};

json summary_json(const daemon::SummaryRecord& s) {
  daemon::JsonWriter w;
  daemon::write_summary(w, s);
  return json::parse(w.view());
}

int run_evaluate(const EvaluateOptions& o) {
  // gyrod's pipeline logs what a service log needs; here only what goes wrong.
  daemon::log::init();
  daemon::log::set_threshold(o.verbose ? daemon::log::Level::info : daemon::log::Level::warning);
  std::optional<config::Config> base;
  if (!o.config.empty()) base = config::load_config_file(o.config);
  const Setup setup = read_setup_file(o.setup, base);
  fs::path store = !o.state_directory.empty() ? fs::path(o.state_directory)
                   : setup.state_directory    ? *setup.state_directory
                                              : fs::path(setup.entries.front().config.journal.directory);
  std::error_code ec;
  // The store is checked as gyrod checks its state directory (owner only, 0750): made so.
  if (store.has_parent_path()) fs::create_directories(store.parent_path(), ec);
  if (!ec && ::mkdir(store.c_str(), 0750) != 0 && errno != EEXIST) ec = std::error_code(errno, std::generic_category());
  if (ec || ::access(store.c_str(), W_OK) != 0) {
    throw InputError("the results store " + store.string() +
                     " cannot be written; give one with --state-dir DIR (or state_directory in the set file)");
  }
  std::ostream& info = (o.output.empty() || o.output == "-") ? std::cerr : std::cout;
  info << "gyroctl evaluate " << o.setup << ": " << setup.entries.size() << " measurement(s) into " << store.string()
       << "/journal\n";

  std::vector<daemon::SummaryRecord> results;
  daemon::ExportSelection selection;
  selection.allow_mixed_scale = o.allow_mixed_scale || setup.allow_mixed_scale;
  for (const SetupEntry& e : setup.entries) {
    info << e.label << ": " << core::fit::to_string(e.config.measurement.kind) << " from " << e.source.string();
    if (!e.readings.empty()) info << " with " << e.metadata.readings.size() << " circle readings";
    info << '\n';
    EvaluationProgress progress;
    if (!o.quiet && isatty(STDERR_FILENO) != 0) {
      progress.frames = [](std::int64_t frames, double t_s) {
        std::cerr << "\r  " << frames << " frames, t = " << static_cast<long long>(t_s) << " s" << std::flush;
      };
    }
    daemon::SummaryRecord s = evaluate_recording(e.config, e.source, e.metadata, store, progress);
    if (progress.frames) std::cerr << "\r\033[K";
    std::string text = summary_text(summary_json(s));
    for (std::size_t at = 0; (at = text.find('\n', at)) != std::string::npos && at + 1 < text.size(); at += 3) {
      text.insert(at + 1, "  ");
    }
    info << "  " << text;
    const std::string id(s.info.id.view());
    if (!e.role) {
      selection.ids.push_back(id);
    } else if (*e.role == "tape_zero") {
      selection.tape_zero = id;
    } else if (*e.role == "gyro1") {
      selection.gyro1 = id;
    } else if (*e.role == "gyro2") {
      selection.gyro2 = id;
    } else if (*e.role == "tracking") {
      selection.tracking = id;
    } else {
      selection.azimuth = id;
    }
    results.push_back(std::move(s));
  }

  const config::Config& first = setup.entries.front().config;
  daemon::MeasurementSet set;
  try {
    set = daemon::build_measurement_set(
        results, selection, daemon::SiteInfo{first.site.latitude_deg, first.scale.sign, first.site.reading_sigma_gon});
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (the results are in " + store.string() +
                     "/journal; fix the set file and evaluate again, or export them with a gyrod on that store)");
  }
  daemon::JsonWriter w;
  w.begin_object();
  w.key("set");
  daemon::write_measurement_set(w, set);
  w.key("sources").begin_object();
  for (const auto& [role, id] : set.sources) w.field(role, id);
  w.end_object();
  w.key("missing").begin_array();
  for (const auto& m : set.missing) w.value(m);
  w.end_array();
  daemon::write_export_notes(w, set);
  w.end_object();
  write_measurement_set(json::parse(w.view()), "gyroctl evaluate " + o.setup, std::string(daemon::kRelease), o.output,
                        o.force);
  return 0;
}

}  // namespace

void add_evaluate_command(CLI::App& app) {
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* evaluate = app.add_subcommand(
      "evaluate",
      "Evaluate a whole set-up's recordings in the office: each measurement of the set file (a native recording,\n"
      "an image-sequence directory or a video file, with its kind, alpha_s, z, circle readings and note) goes\n"
      "through gyrod's own pipeline (readout, fit) into the results store (the journal: gyrod lists them after\n"
      "its next start), begun before its first frame, so that the result equals a live measurement of the same\n"
      "frames bit for bit. Then the measurement set for gyroctl north is written, with the roles and checks of\n"
      "gyroctl export. No gyrod needs to run. The set file's keys: docs/gyroctl.md, \"evaluate\".");
  evaluate->add_option("SETUP", o->setup, "The set file (TOML), e.g. setup.toml")->required();
  evaluate->add_option("-o,--output", o->output,
                       "Write the set to FILE (default: stdout); an existing file needs --force");
  evaluate->add_flag("--force", o->force, "Replace an existing FILE");
  evaluate->add_option("--config", o->config,
                       "A gyrod config file for the fit, site, scale and pointer settings (else the set file's "
                       "config, else the defaults)");
  evaluate->add_option("--state-dir", o->state_directory,
                       "The results store (else the set file's state_directory, else the config's "
                       "journal.directory); results go to DIR/journal");
  evaluate->add_flag("--allow-mixed-scale", o->allow_mixed_scale,
                     "Accept measurements read with different [scale] settings (each calibrated on its own)");
  evaluate->add_flag("-q,--quiet", o->quiet, "No progress on stderr");
  evaluate->add_flag("-v,--verbose", o->verbose, "Log what the pipeline does (capture, fit), as gyrod's log would");
  evaluate->footer(
      "Examples:\n"
      "  gyroctl evaluate setup.toml -o set.json --state-dir ~/gyro-results\n"
      "  gyrosim --set-up /tmp/station && gyroctl evaluate /tmp/station/setup.toml -o /tmp/station/set.json\n"
      "  gyroctl north set.json\n"
      "Exit status: 0 written, 1 a system failure (the store cannot be written), 2 a bad set file, recording or\n"
      "readings file, or results the set refuses (the reason is printed; the results stay in the store).");
  evaluate->callback([o] { exit_with(guarded("evaluate", [&] { return run_evaluate(*o); })); });
}

}  // namespace gyrod::tools::gyroctl
