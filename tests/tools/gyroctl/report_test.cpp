// gyroctl report on simulated measurements: the journal is read back (also torn, also
// with fields this gyroctl does not know), the refit draws the curve the simulation
// used, each plot kind draws data into its area (and nothing when there is none), the
// pages show the result's numbers as `gyroctl results` does, and a PDF of a
// measurement and of a measurement set is written.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <cairo.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/fit/synthetic_series.hpp"
#include "tools/gyroctl/north_input_json.hpp"
#include "tools/gyroctl/report/cairo_handles.hpp"
#include "tools/gyroctl/report/journal_source.hpp"
#include "tools/gyroctl/report/measurement_facts.hpp"
#include "tools/gyroctl/report/measurement_pages.hpp"
#include "tools/gyroctl/report/plots.hpp"
#include "tools/gyroctl/report/report_document.hpp"
#include "tools/gyroctl/report/set_pages.hpp"
#include "tools/gyroctl/results_table.hpp"

namespace gyrod::tools::gyroctl::report {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct Simulated {
  std::string text;
  core::OscillationModel truth;
};

// A journal as gyrod writes it: header, SAMPLE per frame, FIT once a second (the running
// mean's sigma shrinking like 1/t), SUMMARY; `seed` and `duration` vary the run.
Simulated simulated_journal(const std::string& id, std::uint64_t seed, double duration_s,
                            const json& extra_summary = json::object()) {
  core::fit::SeriesSpec spec;
  spec.duration_s = duration_s;
  spec.seed = seed;
  spec.noise_incr = 0.01;
  const core::fit::Series series = core::fit::make_series(spec);
  std::string out = json{{"class", "JOURNAL"}, {"format", 1},    {"release", "0.1.0"},
                         {"id", id},           {"kind", "gyro"}, {"started", "2026-12-13T18:42:37Z"},
                         {"alpha_s", 307.2}}
                        .dump() +
                    "\n";
  double next_fit = 1.0;
  std::int64_t seq = 100;
  for (std::size_t i = 0; i < series.t_s.size(); ++i) {
    seq += (i % 97 == 50) ? 2 : 1;  // a lost frame now and then
    if (i % 1000 == 500) {
      out += json{{"class", "SAMPLE"}, {"seq", seq}, {"t", series.t_s[i]}, {"reason", "no pointer"}}.dump() + "\n";
      continue;
    }
    // A misread now and then: the robust loss must reject it.
    const double u = series.u_incr[i] + (i % 2000 == 1234 ? 0.8 : 0.0);
    out +=
        json{
            {"class", "SAMPLE"}, {"seq", seq}, {"t", series.t_s[i]}, {"position", u}, {"position_px", 320 + 15.625 * u}}
            .dump() +
        "\n";
    if (series.t_s[i] >= next_fit) {
      const double sigma = 0.05 / std::max(1.0, series.t_s[i] / 10.0);
      out += json{{"class", "FIT"},      {"seq", seq},
                  {"t", series.t_s[i]},  {"mean", spec.signal.mean_incr + 0.3 * sigma},
                  {"mean_sigma", sigma}, {"state", sigma <= 1e-3 ? "converged" : "estimating"}}
                 .dump() +
             "\n";
      next_fit += 1.0;
    }
  }
  json summary = {{"class", "SUMMARY"},
                  {"id", id},
                  {"kind", "gyro"},
                  {"started", "2026-12-13T18:42:37Z"},
                  {"ended", "2026-12-13T18:52:37Z"},
                  {"end", "stopped"},
                  {"t", series.t_s.back()},
                  {"frames", static_cast<std::int64_t>(series.t_s.size())},
                  {"frames_lost", 7},
                  {"mean", 0.0811371234},
                  {"mean_sigma", 0.000131},
                  {"omega", 0.0138708781},
                  {"omega_sigma", 4.5e-8},
                  {"amplitude", 6.2171},
                  {"amplitude_sigma", 0.0002},
                  {"damping", -4.46e-6},
                  {"damping_sigma", 1.9e-7},
                  {"omega2", 9.6336104},
                  {"omega2_sigma", 6.2e-6},
                  {"residual_rms", 0.0101},
                  {"state", "converged"},
                  {"alpha_s", 307.2}};
  summary.update(extra_summary);
  out += summary.dump() + "\n";
  return {out, spec.signal};
}

// Dark pixels inside `area` of an image surface (RGB24): what a plot drew there.
double ink_fraction(cairo_surface_t* image, const Rect& area) {
  cairo_surface_flush(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  int dark = 0;
  int total = 0;
  for (int y = static_cast<int>(area.y) + 2; y < static_cast<int>(area.y + area.height) - 2; ++y) {
    for (int x = static_cast<int>(area.x) + 3; x < static_cast<int>(area.x + area.width) - 2; ++x) {
      const auto* p = reinterpret_cast<const std::uint32_t*>(data + y * stride) + x;
      const int r = static_cast<int>((*p >> 16) & 0xff);
      const int g = static_cast<int>((*p >> 8) & 0xff);
      const int b = static_cast<int>(*p & 0xff);
      dark += (r + g + b) < 600 ? 1 : 0;
      ++total;
    }
  }
  return total > 0 ? static_cast<double>(dark) / total : 0.0;
}

// Draws one plot kind alone (1 px per pt) and returns the ink in its data area.
template <class Draw>
double plot_ink(Draw draw) {
  constexpr int kWidth = 500;
  constexpr int kHeight = 200;
  Surface image(cairo_image_surface_create(CAIRO_FORMAT_RGB24, kWidth, kHeight));
  Context cr = make_context(image.get(), "test");
  cairo_set_source_rgb(cr.get(), 1, 1, 1);
  cairo_paint(cr.get());
  const Rect outer{0, 0, kWidth, kHeight};
  draw(cr.get(), outer);
  // PlotFrame's data area inside `outer` (plot_frame.cpp: 48 left, 6 right, 13 top, 22
  // bottom), below the rows of legends and notes at its top.
  constexpr double kLegends = 30;
  return ink_fraction(image.get(), Rect{48, 13 + kLegends, kWidth - 54.0, kHeight - 35.0 - kLegends});
}

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gyroctl-report-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "journal");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ReportTest, AnalysisRefitsTheSimulatedSwing) {
  const Simulated sim = simulated_journal("20261213-184237-gyro", 11, 600.0);
  const MeasurementJournal j = parse_measurement_journal(sim.text, "sim");
  EXPECT_EQ(j.id, "20261213-184237-gyro");
  EXPECT_FALSE(j.torn);
  EXPECT_GT(j.fits.size(), 500U);
  const MeasurementAnalysis a = analyse_measurement(j);
  ASSERT_TRUE(a.has_model) << a.refit_note;
  EXPECT_NEAR(a.model.main.omega_rad_s, sim.truth.main.omega_rad_s, 1e-5);
  EXPECT_NEAR(a.model.mean_incr, sim.truth.mean_incr, 2e-3);
  // The curve the simulation used, at every tenth sample, within a few noise sigmas.
  for (std::size_t i = 0; i < a.t_s.size(); i += 997) {
    EXPECT_NEAR(main_term_at(a.model, a.t_s[i]), main_term_at(sim.truth, a.t_s[i]), 0.01) << a.t_s[i];
  }
  EXPECT_GE(a.rejected, 5);  // the misreads
  EXPECT_EQ(a.reasons.at("no pointer"), static_cast<std::int64_t>(a.unread_t_s.size()));
  EXPECT_GT(a.seq_gaps, 100);
  ASSERT_TRUE(a.converged_at_s.has_value());
  EXPECT_NEAR(*a.converged_at_s, 500.0, 2.0);  // sigma 0.05 / (t/10) reaches 1e-3 at t = 500 s
  // The residual spectrum's largest peak is the overtone (0.01 incr at 9.63 rad/s).
  ASSERT_FALSE(a.spectrum_amplitude_incr.empty());
  std::size_t peak = 0;
  for (std::size_t i = 1; i < a.spectrum_amplitude_incr.size(); ++i) {
    if (a.spectrum_amplitude_incr[i] > a.spectrum_amplitude_incr[peak]) peak = i;
  }
  EXPECT_NEAR(a.spectrum_omega_rad_s[peak], 9.6336, 2 * a.spectrum_resolution_rad_s);
  EXPECT_NEAR(a.spectrum_amplitude_incr[peak], 0.0075, 0.004);  // decayed by e^{-1e-3 t}, Hann scalloping
  ASSERT_TRUE(a.white_ratio.has_value());
  EXPECT_LT(*a.white_ratio, 1.5) << a.verdict;  // white readout noise: the model is adequate
  EXPECT_THAT(a.verdict, HasSubstr("adequate"));
}

TEST_F(ReportTest, EachPlotDrawsDataIntoItsAreaAndNothingWithoutData) {
  const Simulated sim = simulated_journal("20261213-184237-gyro", 12, 400.0);
  const MeasurementJournal j = parse_measurement_journal(sim.text, "sim");
  const MeasurementAnalysis a = analyse_measurement(j);
  ASSERT_TRUE(a.has_model);
  const MeasurementJournal empty = parse_measurement_journal(
      json{{"class", "JOURNAL"}, {"format", 1}, {"id", "x"}, {"kind", "gyro"}}.dump() + "\n", "empty");
  const MeasurementAnalysis none = analyse_measurement(empty);
  using Plot = void (*)(cairo_t*, const Rect&, const MeasurementJournal&, const MeasurementAnalysis&);
  for (const auto& [name, plot] : std::vector<std::pair<std::string, Plot>>{{"swing", draw_swing_plot},
                                                                            {"residuals", draw_residual_plot},
                                                                            {"running mean", draw_running_mean_plot},
                                                                            {"overtone", draw_overtone_plot},
                                                                            {"spectrum", draw_spectrum_plot}}) {
    const double with_data = plot_ink([&](cairo_t* cr, const Rect& r) { plot(cr, r, j, a); });
    const double without = plot_ink([&](cairo_t* cr, const Rect& r) { plot(cr, r, empty, none); });
    EXPECT_GT(with_data, 0.005) << name;
    EXPECT_LT(without, with_data / 3) << name;  // an empty journal draws (almost) nothing there
  }
}

TEST_F(ReportTest, PagesShowTheNumbersAsResultsDoesAndUnknownFields) {
  const json extra = {{"station", "P12 north portal"},
                      {"mean_sigma_stat", 0.00012},
                      {"mean_sigma_sys", 0.00005},
                      {"camera_shift_px", 0.04},
                      {"scale", {{"zero_px", 320.0}, {"px_per_incr", 15.625}}},
                      {"readings", json::array({{{"at", "2026-12-13T18:43:00Z"}, {"alpha_s", 307.2}}})},
                      {"something_new", "kept"}};
  const Simulated sim = simulated_journal("20261213-184237-gyro", 13, 300.0, extra);
  const MeasurementJournal j = parse_measurement_journal(sim.text, "sim");
  const MeasurementAnalysis a = analyse_measurement(j);
  const auto cells = result_columns(j.result());
  EXPECT_EQ(cells[5], "+0.08114 ± 0.00013");  // as gyroctl results prints it
  EXPECT_EQ(cells[6], "452.98");
  std::string all;
  for (const auto& row : parameter_rows(j, a)) all += row[0] + " " + row[1] + "\n";
  for (const auto& [k, v] : metadata_rows(j)) all += k + " " + v + "\n";
  for (const auto& [k, v] : frame_rows(j, a)) all += k + " " + v + "\n";
  EXPECT_THAT(all, HasSubstr("+0.08114 ± 0.00013"));
  EXPECT_THAT(all, HasSubstr("0.0138708781 ± 4.5e-08"));  // ω with its sigma
  EXPECT_THAT(all, HasSubstr("P12 north portal"));
  EXPECT_THAT(all, HasSubstr("0.000120"));  // sigma of b, statistical
  EXPECT_THAT(all, HasSubstr("zero_px 320"));
  EXPECT_THAT(all, HasSubstr("something_new kept"));
  EXPECT_THAT(all, HasSubstr("0.040 px"));
}

TEST_F(ReportTest, TornJournalKeepsWhatIsComplete) {
  Simulated sim = simulated_journal("20261213-184237-gyro", 14, 120.0);
  const std::size_t summary_at = sim.text.rfind('\n', sim.text.rfind("\"SUMMARY\"")) + 1;
  const std::string torn = sim.text.substr(0, summary_at + 20);  // cut inside the SUMMARY
  const MeasurementJournal j = parse_measurement_journal(torn, "torn");
  EXPECT_TRUE(j.torn);
  EXPECT_FALSE(j.summary.is_object());
  EXPECT_EQ(j.result().value("kind", ""), "gyro");  // the header stands in
  EXPECT_GT(j.samples.size(), 2900U);
  EXPECT_THROW((void)parse_measurement_journal("{\"class\":\"SAMPLE\"}\n", "x"), gyrod::InputError);
  EXPECT_THROW((void)parse_measurement_journal("", "x"), gyrod::InputError);
}

TEST_F(ReportTest, PdfOfAMeasurementAndOfASetFromAJournalDirectory) {
  const std::string gyro1 = "20261213-100000-gyro";
  const std::string gyro2 = "20261213-110000-gyro";
  for (const auto& [id, seed] : {std::pair{gyro1, 21}, std::pair{gyro2, 22}}) {
    std::ofstream(dir_ / "journal" / (id + ".ndjson")) << simulated_journal(id, seed, 200.0).text;
  }
  auto source = directory_source(dir_.string());  // the state directory: journal/ inside
  EXPECT_EQ(source->last_ids(1), std::vector<std::string>{gyro2});
  EXPECT_THROW((void)source->load("20990101-000000-gyro"), gyrod::InputError);
  EXPECT_THROW((void)directory_source((dir_ / "nothing").string()), gyrod::InputError);

  ReportDocument document;
  document.footer = "test";
  auto m = std::make_shared<MeasurementReport>();
  m->journal = source->load(gyro1);
  m->analysis = analyse_measurement(m->journal);
  add_measurement_pages(document, m);
  EXPECT_EQ(document.pages.size(), 2U);
  EXPECT_EQ(document.figures.size(), 5U);

  // A set: the paper's Table 3 with the two simulated results as its settings.
  std::ifstream example(std::string(GYROD_SOURCE_DIR) + "/docs/examples/north-table3.json");
  json set = json::parse(example);
  set["meta"] = {{"sources", {{"gyro1", gyro1}, {"gyro2", gyro2}, {"tape_zero", "20261213-090000-tape-zero"}}}};
  const fs::path set_file = dir_ / "set.json";
  std::ofstream(set_file) << set.dump(2);
  auto s = std::make_shared<SetReport>();
  s->file = set_file.string();
  s->set = set;
  s->inputs = parse_north_inputs(set.dump());
  s->result = core::north::solve_north(s->inputs, {.samples = 1000, .seed = 1});
  for (const auto& [role, id] : {std::pair{std::string("gyro1"), gyro1}, std::pair{std::string("gyro2"), gyro2}}) {
    auto r = std::make_shared<MeasurementReport>();
    r->journal = source->load(id);
    r->analysis = analyse_measurement(r->journal);
    s->measurements[role] = r;
  }
  s->missing["tape_zero"] = "no journal of 20261213-090000-tape-zero";
  add_set_pages(document, s);
  EXPECT_EQ(document.pages.size(), 4U);

  const fs::path pdf = dir_ / "report.pdf";
  write_pdf(document, pdf.string(), false);
  std::ifstream in(pdf, std::ios::binary);
  std::string head(5, '\0');
  in.read(head.data(), 5);
  EXPECT_EQ(head, "%PDF-");
  EXPECT_GT(fs::file_size(pdf), 20000U);
  EXPECT_FALSE(fs::exists(dir_ / "report.pdf.partial"));
  EXPECT_THROW(write_pdf(document, pdf.string(), false), gyrod::InputError);  // never replaced without --force
  const auto svgs = write_svgs(document, (dir_ / "svg").string());
  EXPECT_EQ(svgs.size(), document.figures.size() + document.pages.size());
  const auto pngs = write_pngs(document, (dir_ / "png").string(), 40);
  EXPECT_EQ(pngs.size(), svgs.size());
  for (const auto& f : pngs) EXPECT_GT(fs::file_size(f), 500U) << f;
}

}  // namespace
}  // namespace gyrod::tools::gyroctl::report
