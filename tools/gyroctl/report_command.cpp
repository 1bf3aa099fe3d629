// gyroctl report ID... -o FILE.pdf | --set SET.json: the measurement protocol to look at
// and file, drawn with cairo from the journal: offline from a journal
// directory (--journal DIR: no gyrod needed) or through gyrod (the JOURNAL request).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "core/error.hpp"
#include "core/north/north_solver.hpp"
#include "daemon/utc_time.hpp"
#include "tools/gyroctl/command_support.hpp"
#include "tools/gyroctl/gyrod_client.hpp"
#include "tools/gyroctl/north_input_json.hpp"
#include "tools/gyroctl/report/journal_source.hpp"
#include "tools/gyroctl/report/measurement_pages.hpp"
#include "tools/gyroctl/report/report_document.hpp"
#include "tools/gyroctl/report/set_pages.hpp"
#include "tools/gyroctl/subcommands.hpp"

namespace gyrod::tools::gyroctl {

namespace {

namespace fs = std::filesystem;
using report::JournalSource;

struct ReportOptions {
  std::vector<std::string> ids;
  std::string set;
  std::optional<std::size_t> last;
  std::string output;
  std::string svg;
  std::string png;
  double dpi = 150;
  std::string journal;
  std::string socket;
  bool force = false;
  bool set_only = false;
};

constexpr const char* kStateJournal = "/var/lib/gyrod";

std::shared_ptr<const report::MeasurementReport> measurement(JournalSource& source, const std::string& id) {
  auto m = std::make_shared<report::MeasurementReport>();
  m->journal = source.load(id);
  m->analysis = report::analyse_measurement(m->journal);
  return m;
}

std::shared_ptr<const report::SetReport> set_report(JournalSource& source, const std::string& file) {
  auto s = std::make_shared<report::SetReport>();
  s->file = file;
  const std::string text = report::read_text_file(file);
  s->inputs = parse_north_inputs(text);
  s->set = nlohmann::json::parse(text);
  s->result = core::north::solve_north(s->inputs, {.samples = 100000, .seed = 1});
  const nlohmann::json meta = s->set.value("meta", nlohmann::json::object());
  const nlohmann::json sources = meta.is_object() ? meta.value("sources", nlohmann::json::object()) : nlohmann::json();
  for (const std::string& role : report::set_roles()) {
    if (!sources.is_object() || !sources.contains(role) || !sources.at(role).is_string()) continue;
    const std::string id = sources.at(role).get<std::string>();
    try {
      s->measurements[role] = measurement(source, id);
    } catch (const InputError& e) {
      s->missing[role] = e.what();
    } catch (const SystemError& e) {
      s->missing[role] = e.what();
    } catch (const GyrodError& e) {
      s->missing[role] = std::string("gyrod: ") + e.what();
    }
  }
  return s;
}

int run_report(const ReportOptions& o) {
  if (o.ids.empty() && o.set.empty() && !o.last) {
    throw InputError("name the results (ID..., or --last N) or a measurement set (--set SET.json)");
  }
  if (o.output.empty() && o.svg.empty() && o.png.empty()) {
    throw InputError("where to: -o FILE.pdf, --svg DIR or --png DIR");
  }
  if (!o.output.empty() && !o.force && fs::exists(o.output)) {
    throw InputError("-o " + o.output + ": the file exists; choose another name or add --force");
  }
  std::unique_ptr<GyrodClient> client;
  std::unique_ptr<JournalSource> source;
  if (!o.journal.empty()) {
    source = report::directory_source(o.journal);
  } else {
    try {
      client = std::make_unique<GyrodClient>(resolve_socket_path(o.socket));
      source = report::gyrod_source(*client);
    } catch (const SystemError& e) {
      std::error_code error;
      if (!fs::is_directory(fs::path(kStateJournal) / "journal", error)) {
        throw SystemError(std::string(e.what()) + "; offline, from a copy of gyrod's journal: --journal DIR",
                          e.error_number());
      }
      std::cerr << "gyroctl report: " << e.what() << "; reading the journal in " << kStateJournal << " instead\n";
      source = report::directory_source(kStateJournal);
    }
  }
  const auto started = std::chrono::steady_clock::now();
  report::ReportDocument document;
  document.footer = "gyroctl report, drawn " + daemon::utc_iso8601(std::chrono::system_clock::now()) + " from " +
                    source->description();
  if (!o.set.empty()) {
    const auto s = set_report(*source, o.set);
    report::add_set_pages(document, s);
    for (const auto& [role, why] : s->missing) {
      std::cerr << "gyroctl report: " << role << ": " << why << " (the set's page says so)\n";
    }
    if (!o.set_only) {
      std::vector<std::string> added;  // a result in two roles gets its pages once
      for (const std::string& role : report::set_roles()) {
        const auto found = s->measurements.find(role);
        if (found == s->measurements.end()) continue;
        if (std::find(added.begin(), added.end(), found->second->journal.id) != added.end()) continue;
        added.push_back(found->second->journal.id);
        report::add_measurement_pages(document, found->second);
      }
    }
  }
  std::vector<std::string> ids = o.ids;
  if (o.last) {
    const auto more = source->last_ids(*o.last);
    ids.insert(ids.end(), more.begin(), more.end());
  }
  for (const std::string& id : ids) report::add_measurement_pages(document, measurement(*source, id));
  const auto analysed = std::chrono::steady_clock::now();

  if (!o.output.empty()) {
    report::write_pdf(document, o.output, o.force);
    std::error_code error;
    const auto bytes = fs::file_size(o.output, error);
    std::cout << "wrote " << o.output << ": " << document.pages.size() << " pages, " << (bytes + 512) / 1024
              << " KiB\n";
  }
  if (!o.svg.empty()) {
    const auto files = report::write_svgs(document, o.svg);
    std::cout << "wrote " << files.size() << " SVG files to " << o.svg << "\n";
  }
  if (!o.png.empty()) {
    const auto files = report::write_pngs(document, o.png, o.dpi);
    std::cout << "wrote " << files.size() << " PNG files to " << o.png << "\n";
  }
  const auto seconds = [](auto from, auto to) { return std::chrono::duration<double>(to - from).count(); };
  std::fprintf(stderr, "gyroctl report: journals read and refitted in %.2f s, drawn and written in %.2f s\n",
               seconds(started, analysed), seconds(analysed, std::chrono::steady_clock::now()));
  return 0;
}

}  // namespace

void add_report_command(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* report = app.add_subcommand(
      "report",
      "The measurement protocol to look at and file, as a PDF (A4): per measurement the swing with the fit, the\n"
      "residuals with rejected frames and the adequacy verdict, the running mean ± sigma settling into its target\n"
      "band and when \"you may stop\" came on, the residual spectrum, the parameters with sigma, frames and readout,\n"
      "and the metadata; per measurement set (--set) the constants, alpha_K, W with sigma, the budget, the\n"
      "measurements and every input, so that the page alone lets a checker recompute the result. Drawn from\n"
      "gyrod's journal: through gyrod, or offline from a journal directory (--journal DIR: a copy of gyrod's\n"
      "state directory on another computer is enough).");
  report->add_option("ID", o->ids, "Result ids (gyroctl results lists them), or journal files (*.ndjson)");
  report->add_option("--set", o->set, "A measurement set (gyroctl export writes it), with its north computation");
  report->add_option("--last", o->last, "The last N results")->check(CLI::PositiveNumber);
  report->add_option("-o,--output", o->output, "Write the PDF to FILE (an existing one needs --force)");
  report->add_option("--svg", o->svg, "Write every figure and page as an SVG file into DIR");
  report->add_option("--png", o->png, "Write every figure and page as a PNG file into DIR");
  report->add_option("--dpi", o->dpi, "Resolution of the PNG files")
      ->check(CLI::Range(30.0, 1200.0))
      ->capture_default_str();
  report->add_option("--journal", o->journal,
                     "Offline: gyrod's state directory (journal.directory), its journal/ folder, or a copy of either");
  report->add_flag("--force", o->force, "Replace an existing FILE");
  report->add_flag("--set-only", o->set_only, "With --set: the set's pages only, not each measurement's");
  add_socket_option(report, o->socket);
  report->footer(
      "Examples:\n"
      "  gyroctl report 20250301-101502-gyro -o setting1.pdf\n"
      "  gyroctl report --last 3 -o today.pdf\n"
      "  gyroctl report --set station12.json -o station12.pdf        # set, then each measurement\n"
      "  gyroctl report --journal /media/usb/gyrod 20250301-101502-gyro -o setting1.pdf   # offline\n"
      "  gyroctl report 20250301-101502-gyro --svg figures/ --png figures/\n"
      "Exit status: 0 written, 1 gyrod cannot be reached or a file cannot be written, 2 bad id, file or option.");
  report->callback([o] { exit_with(guarded("report", [&] { return run_report(*o); })); });
}

}  // namespace gyrod::tools::gyroctl
