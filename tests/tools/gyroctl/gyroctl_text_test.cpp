// What gyroctl prints for people and how it reads its input, without gyrod: numbers
// with sigmas, durations, states, the trace plot, the watch line and screen, the
// status and results views, and the export's role assignment.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "tools/gyroctl/export_roles.hpp"
#include "tools/gyroctl/gyrod_client.hpp"
#include "tools/gyroctl/measurement_text.hpp"
#include "tools/gyroctl/results_table.hpp"
#include "tools/gyroctl/status_view.hpp"
#include "tools/gyroctl/text_format.hpp"
#include "tools/gyroctl/trace_plot.hpp"
#include "tools/gyroctl/watch_view.hpp"

namespace gyrod::tools::gyroctl {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;

// Visible characters of a UTF-8 line without colour escapes.
std::size_t visible_width(const std::string& s) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\x1b') {
      while (i < s.size() && s[i] != 'm') ++i;
      continue;
    }
    if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) ++n;
  }
  return n;
}

TEST(TextFormat, SigmaGivesTheDecimals) {
  EXPECT_EQ(decimals_for_sigma(0.00021), 5);
  EXPECT_EQ(decimals_for_sigma(1.3), 1);
  EXPECT_EQ(decimals_for_sigma(25.0), 0);
  EXPECT_EQ(decimals_for_sigma(0.0), 4);  // no sigma: the fallback
  // Two significant digits of sigma, whatever its decade.
  for (double sigma : {3.7e-7, 4.2e-4, 0.055, 0.61}) {
    const std::string s = value_sigma(1.0, sigma);
    const std::string sigma_text = s.substr(s.find("± ") + std::string("± ").size());
    const double back = std::stod(sigma_text);
    EXPECT_NEAR(back, sigma, 0.051 * sigma) << s;
    EXPECT_LE(sigma_text.size(), static_cast<std::size_t>(decimals_for_sigma(sigma) + 2)) << s;
  }
}

TEST(TextFormat, ValueWithSigma) {
  EXPECT_EQ(value_sigma(0.081143, 0.00021), "0.08114 ± 0.00021");
  EXPECT_EQ(value_sigma(0.081143, 0.00021, 4, true), "+0.08114 ± 0.00021");
  EXPECT_EQ(value_sigma(-2.5, std::nullopt, 2), "-2.50");
  EXPECT_EQ(fixed(std::nan(""), 3), "-");
  // A frequency: tiny sigma on a small value stays readable, value and sigma both there.
  const std::string omega = value_sigma(0.0138709303, 1.77e-7);
  EXPECT_THAT(omega, HasSubstr("0.01387093"));
  EXPECT_THAT(omega, HasSubstr("0.00000018"));
}

TEST(TextFormat, Durations) {
  EXPECT_EQ(duration_text(3.25), "3.2 s");
  EXPECT_EQ(duration_text(42.9), "42 s");
  EXPECT_EQ(duration_text(130.0), "2 min 10 s");
  EXPECT_EQ(duration_text(3900.0), "1 h 05 min");
  EXPECT_EQ(duration_text(-1.0), "0.0 s");
  EXPECT_EQ(duration_text(INFINITY), "-");
}

TEST(TextFormat, PeriodAndStates) {
  EXPECT_NEAR(period_s(2.0 * std::numbers::pi / 453.0), 453.0, 1e-9);
  EXPECT_THAT(state_words("converged"), HasSubstr("you may stop"));
  EXPECT_THAT(state_words("estimating"), HasSubstr("keep going"));
  EXPECT_THAT(state_words("suspect"), HasSubstr("does not describe the data"));
  EXPECT_EQ(state_words("something-new"), "something-new");  // a newer gyrod's state shown as it is
}

TEST(TextFormat, ShortSource) {
  EXPECT_EQ(short_source("sim"), "sim");
  EXPECT_EQ(short_source(R"(v4l2:/dev/video0 ({"format":{"width":640,"height":480,"pixelformat":"GREY","fps":25}}))"),
            "v4l2:/dev/video0 640x480 GREY 25 fps");
  EXPECT_EQ(short_source("v4l2:/dev/video0 (not json)"), "v4l2:/dev/video0");
}

TEST(SocketPath, OptionThenEnvironmentThenDefault) {
  ::unsetenv(kSocketEnvironment);
  EXPECT_EQ(resolve_socket_path(""), kDefaultSocket);
  ::setenv(kSocketEnvironment, "/tmp/env.sock", 1);
  EXPECT_EQ(resolve_socket_path(""), "/tmp/env.sock");
  EXPECT_EQ(resolve_socket_path("/tmp/option.sock"), "/tmp/option.sock");
  ::unsetenv(kSocketEnvironment);
}

TEST(SocketPath, ConnectErrorsNameThePathAndTheFix) {
  const std::string path = "/run/gyrod/gyrod.sock";
  EXPECT_THAT(explain_connect_error(path, ENOENT), HasSubstr(path));
  EXPECT_THAT(explain_connect_error(path, ENOENT), HasSubstr("systemctl status gyrod"));
  EXPECT_THAT(explain_connect_error(path, ECONNREFUSED), HasSubstr("nothing listens"));
  EXPECT_THAT(explain_connect_error(path, EACCES), HasSubstr("permission denied on " + path));
  EXPECT_THAT(explain_connect_error(path, EIO), HasSubstr(std::strerror(EIO)));
}

TEST(GyrodClientTest, NoSocketIsASystemErrorWithTheFix) {
  try {
    GyrodClient client("/nonexistent-dir/gyrod.sock");
    FAIL() << "connected to nothing";
  } catch (const SystemError& e) {
    EXPECT_EQ(e.error_number(), ENOENT);
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent-dir/gyrod.sock"));
    EXPECT_THAT(e.what(), HasSubstr("is gyrod running"));
  }
  EXPECT_THROW(GyrodClient(std::string(200, 'x')), InputError);  // longer than sun_path
}

TEST(TracePlotTest, SwingFillsTheRowsAndTheMeanIsDashed) {
  TracePlot plot;
  const double omega = 2.0 * std::numbers::pi / 60.0;
  for (int i = 0; i <= 1200; ++i) plot.add(i * 0.1, 0.5 + 6.0 * std::sin(omega * i * 0.1));
  const int width = 60;
  const int rows = 7;
  const auto lines = plot.render(width, rows, 120.0, 0.5);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(rows));
  for (const auto& l : lines) EXPECT_EQ(l.size(), static_cast<std::size_t>(width)) << l;
  // The extremes label the top and bottom rows; every row is reached by the swing.
  EXPECT_THAT(lines.front(), HasSubstr("+6.500"));
  EXPECT_THAT(lines.back(), HasSubstr("-5.500"));
  for (const auto& l : lines) EXPECT_THAT(l, HasSubstr("*")) << l;
  // The mean 0.5 sits in the middle row: dashes there, none elsewhere.
  EXPECT_THAT(lines[rows / 2], HasSubstr("- -"));
  EXPECT_THAT(lines[0].substr(10), Not(HasSubstr("- -")));
}

TEST(TracePlotTest, EarlierTimeStartsANewTraceAndNothingGivesNothing) {
  TracePlot plot;
  EXPECT_TRUE(plot.render(60, 5, 60.0, std::nullopt).empty());
  plot.add(100.0, 5.0);
  plot.add(0.0, -3.0);  // a new measurement
  plot.add(1.0, -3.0);
  const auto lines = plot.render(60, 5, 60.0, std::nullopt);
  ASSERT_EQ(lines.size(), 5U);
  EXPECT_THAT(lines.front(), Not(HasSubstr("+5.000")));         // the old trace is gone
  EXPECT_TRUE(plot.render(15, 5, 60.0, std::nullopt).empty());  // too narrow to draw
}

json frame(double t, double position, std::optional<double> mean, const std::string& state) {
  json f = {{"class", "FRAME"},
            {"seq", 10},
            {"t", t},
            {"position", position},
            {"position_px", 320.0 + 15.625 * position},
            {"state", state},
            {"frames_lost", 3},
            {"measurement", "20250301-101502-gyro"}};
  if (mean) {
    f["mean"] = *mean;
    f["mean_sigma"] = 0.00042;
    f["omega"] = 2.0 * std::numbers::pi / 453.0;
    f["omega_sigma"] = 1e-6;
    f["time_to_target"] = 75.0;
  }
  return f;
}

TEST(WatchView, LineCarriesTheNumbersAReaderNeeds) {
  const std::string early = render_watch_line(frame(12.5, 1.23456, std::nullopt, "acquiring"));
  EXPECT_THAT(early, HasSubstr("t 12.50 s"));
  EXPECT_THAT(early, HasSubstr("position +1.23"));
  EXPECT_THAT(early, Not(HasSubstr("mean")));  // no value yet: nothing made up
  EXPECT_THAT(early, HasSubstr("lost 3"));
  const std::string later = render_watch_line(frame(200.0, -4.0, 0.08114, "estimating"));
  EXPECT_THAT(later, HasSubstr("mean +0.08114 ± 0.00042"));
  EXPECT_THAT(later, HasSubstr("period 453.00 s"));
  EXPECT_THAT(later, HasSubstr("target σ in 1 min 15 s"));
  EXPECT_THAT(render_watch_line(frame(400.0, 0, 0.08114, "converged")), Not(HasSubstr("target σ in")));
  EXPECT_EQ(render_watch_line({{"class", "VERSION"}}), "");
  EXPECT_THAT(render_watch_line({{"class", "SUMMARY"}, {"id", "x"}, {"end", "stopped"}, {"frames", 9}}),
              HasSubstr("x ended (stopped)"));
}

TEST(WatchView, ScreenFitsTheTerminalAndSaysTheState) {
  WatchModel model;
  model.source = "sim";
  for (int i = 0; i < 600; ++i) model.take(frame(i * 0.5, 6.0 * std::sin(i * 0.02), 0.08114, "converged"), i * 0.5);
  for (const int width : {40, 80, 132}) {
    const auto lines = render_watch_screen(model, {.width = width, .height = 24, .color = true});
    ASSERT_FALSE(lines.empty());
    EXPECT_LE(lines.size(), 24U);
    std::string all;
    for (const auto& l : lines) {
      EXPECT_LE(visible_width(l), static_cast<std::size_t>(width)) << l;
      all += l + "\n";
    }
    if (width >= 80) {
      EXPECT_THAT(all, HasSubstr("you may stop"));
      EXPECT_THAT(all, HasSubstr("0.08114"));
      EXPECT_THAT(all, HasSubstr("*"));  // the trace
    }
  }
  const auto plain = render_watch_screen(model, {.width = 80, .height = 24, .color = false});
  for (const auto& l : plain) EXPECT_EQ(l.find('\x1b'), std::string::npos) << l;
}

// A suspect fit says why, and the fit's events are shown, never silence.
TEST(WatchView, SuspectStateAndEventsAreShown) {
  const std::string reason =
      "suspect: the robust loss rejects the frames since t = 450.0 s (100 % of the last 10 s): the readout left the "
      "fitted swing (camera knocked? misreads?)";
  json f = frame(460.0, 1.0, 0.08114, "suspect");
  f["state_reason"] = reason;
  const json event = {{"class", "EVENT"},
                      {"event", "rejected_run"},
                      {"measurement", "20250301-101502-gyro"},
                      {"seq", 11301},
                      {"t", 452.04},
                      {"since", 450.0},
                      {"frames", 51},
                      {"message", "the robust loss rejects the frames since t = 450.0 s (51 frames)"}};
  EXPECT_THAT(render_watch_line(f), HasSubstr("suspect: the fit does not describe the data (" + reason + ")"));
  EXPECT_EQ(render_watch_line(event),
            "event rejected_run at t 452.04 s: the robust loss rejects the frames since t = 450.0 s (51 frames)");
  WatchModel model;
  model.take({{"class", "MEASUREMENT"}, {"event", "started"}, {"id", "20250301-101502-gyro"}, {"kind", "gyro"}}, 0);
  model.take(event, 452.0);
  model.take(f, 460.0);
  std::string all;
  for (const auto& l : render_watch_screen(model, {.width = 200, .height = 30, .color = false})) all += l + "\n";
  EXPECT_THAT(all, HasSubstr("suspect: the fit does not describe the data"));
  EXPECT_THAT(all, HasSubstr("why: " + reason));
  EXPECT_THAT(all, HasSubstr("event at t 7 min 32 s: the robust loss rejects the frames since t = 450.0 s"));
  // A new measurement forgets the last one's event.
  model.take({{"class", "MEASUREMENT"}, {"event", "started"}, {"id", "20250301-103000-gyro"}, {"kind", "gyro"}}, 500);
  model.take(frame(1.0, 1.0, std::nullopt, "acquiring"), 501.0);
  all.clear();
  for (const auto& l : render_watch_screen(model, {.width = 200, .height = 30, .color = false})) all += l + "\n";
  EXPECT_THAT(all, Not(HasSubstr("event at")));
}

// A phone held upright: 40 columns. Every number a surveyor needs is on the screen, the
// trace has its time axis, and a watch started mid-measurement shows gyrod's HISTORY:
// the whole swing from the start, with the fitted curve.
TEST(WatchView, FortyColumnsWithHistoryAndATimeAxis) {
  WatchModel model;
  model.source = "v4l2:/dev/video0 (long details)";
  model.take({{"class", "MEASUREMENT"}, {"event", "started"}, {"id", "20250301-101502-gyro"}, {"kind", "gyro"}}, 0);
  json history = {{"class", "HISTORY"}, {"id", "20250301-101502-gyro"}, {"running", true}};
  json t = json::array();
  json lo = json::array();
  json hi = json::array();
  const double w = 2.0 * std::numbers::pi / 453.0;
  for (int i = 0; i < 300; ++i) {
    const double ti = i * 1.5;
    t.push_back(ti);
    lo.push_back(6.0 * std::cos(w * ti) - 0.05);
    hi.push_back(6.0 * std::cos(w * ti) + 0.05);
  }
  history["t"] = t;
  history["min"] = lo;
  history["max"] = hi;
  history["model"] = {{"mean", 0.08114}, {"amplitude", 6.0}, {"damping", 0.0}, {"omega", w}, {"phase", 0.0}};
  model.take(history, 0);
  EXPECT_FALSE(model.trace.empty());  // before any FRAME: the swing so far
  EXPECT_NEAR(curve_at(*model.curve, 0.0), 6.08114, 1e-9);
  model.take(frame(450.0, 6.0 * std::cos(w * 450.0), 0.08114, "converged"), 0);
  const auto lines = render_watch_screen(model, {.width = 40, .height = 30, .color = false});
  std::string all;
  for (const auto& l : lines) {
    EXPECT_LE(visible_width(l), 40U) << l;
    all += l + "\n";
  }
  EXPECT_THAT(all, HasSubstr("you may stop"));
  EXPECT_THAT(all, HasSubstr("+0.08114 ± 0.00042"));
  EXPECT_THAT(all, HasSubstr("453.00"));  // the period on its own line
  EXPECT_THAT(all, HasSubstr("20250301-101502-gyro"));
  EXPECT_THAT(all, HasSubstr("frames lost 3"));
  EXPECT_THAT(all, HasSubstr("+---"));  // the time axis ...
  EXPECT_THAT(all, HasSubstr("5:00"));  // ... labelled in min:s since the start
  EXPECT_THAT(all, HasSubstr("*"));
  // The swing from HISTORY reaches both turning points: +6 at t = 0 and -6 at 226 s.
  EXPECT_THAT(all, HasSubstr("+6.0"));
  EXPECT_THAT(all, HasSubstr("-6.0"));
}

TEST(TracePlotTest, TimeAxisAndFittedCurve) {
  TracePlot plot;
  for (int i = 0; i <= 120; ++i) plot.add(i * 1.0, i < 60 ? 1.0 : -1.0);
  TracePlot::Style style;
  style.time_axis = true;
  const auto lines = plot.render(40, 4, 120.0, std::nullopt, style);
  ASSERT_EQ(lines.size(), 6U);  // 4 rows, the axis, its labels
  EXPECT_THAT(lines[4], HasSubstr("+---"));
  EXPECT_THAT(lines[5], HasSubstr("1:00"));
  style.relative_time = true;
  EXPECT_THAT(plot.render(40, 4, 120.0, std::nullopt, style)[5], HasSubstr("-1:00"));
  // The curve shows as dots where no sample is: a plot with only the curve's trace.
  TracePlot sparse;
  sparse.add(0.0, 1.0);
  sparse.add(100.0, -1.0);
  style.relative_time = false;
  style.curve = [](double t) { return 1.0 - t / 50.0; };
  std::string dots;
  for (const auto& l : sparse.render(40, 5, 100.0, std::nullopt, style)) dots += l;
  EXPECT_GT(std::count(dots.begin(), dots.end(), '.'), 10);
  EXPECT_EQ(TracePlot::time_label(75.0, false), "1:15");
  EXPECT_EQ(TracePlot::time_label(-30.0, false), "-30s");
}

TEST(StatusView, IdleAndRunning) {
  json status = {
      {"class", "STATUS"}, {"release", "0.1.0"}, {"source", "sim"},  {"state", "idle"}, {"source_state", "streaming"},
      {"fps", 25.0},       {"frames", 1000},     {"frames_lost", 2}, {"clients", 1},    {"uptime", 40.0},
      {"journal", "ok"},   {"recovered", 0}};
  const std::string idle = status_text(status, "/tmp/x.sock");
  EXPECT_THAT(idle, HasSubstr("/tmp/x.sock"));
  EXPECT_THAT(idle, HasSubstr("sim"));
  status["journal"] = "failing";
  EXPECT_THAT(status_text(status, "/tmp/x.sock"), HasSubstr("FAILING: measurements are not crash-safe"));
  status.update(frame(100.0, 2.0, 0.08114, "estimating"));
  status["class"] = "STATUS";
  status["kind"] = "gyro";
  const std::string running = status_text(status, "/tmp/x.sock");
  EXPECT_THAT(running, HasSubstr("20250301-101502-gyro"));
  EXPECT_THAT(running, HasSubstr("0.08114 ± 0.00042"));
  // The values line up in one column, whatever characters the labels hold.
  std::vector<std::size_t> columns;
  for (std::size_t b = 0, e; (e = running.find('\n', b)) != std::string::npos; b = e + 1) {
    const std::string line = running.substr(b, e - b);
    if (line.rfind("  ", 0) != 0 || line.size() < 16) continue;
    std::size_t i = 2;
    while (i < line.size() && !(line[i] == ' ' && line[i + 1] == ' ')) ++i;
    while (i < line.size() && line[i] == ' ') ++i;
    columns.push_back(visible_width(line.substr(0, i)));
  }
  ASSERT_GE(columns.size(), 5U);
  for (const auto c : columns) EXPECT_EQ(c, columns.front()) << running;
}

json results_fixture() {
  return json::array({
      {{"id", "a-tape"}, {"kind", "tape-zero"}, {"end", "stopped"}, {"mean", -0.42}, {"mean_sigma", 0.001}},
      {{"id", "b-gyro"}, {"kind", "gyro"}, {"end", "stopped"}, {"alpha_s", 307.2}, {"mean", 0.08}},
      {{"id", "c-gyro"}, {"kind", "gyro"}, {"end", "stopped"}, {"alpha_s", 307.0}, {"mean", 1.2}},
      {{"id", "d-track"}, {"kind", "tracking"}, {"end", "stopped"}, {"w1k", 0.0133}},
      {{"id", "e-azimuth"}, {"kind", "gyro"}, {"end", "stopped"}, {"alpha_s", 307.1}, {"z", 42.3}, {"mean", 0.5}},
  });
}

TEST(ResultsTable, OneRowPerResultWithItsNumbers) {
  const json results = results_fixture();
  const std::string table = results_table(results);
  std::vector<std::string> lines;
  for (std::size_t b = 0, e; (e = table.find('\n', b)) != std::string::npos; b = e + 1) {
    lines.push_back(table.substr(b, e - b));
  }
  ASSERT_EQ(lines.size(), results.size() + 1);  // a header
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_THAT(lines[i + 1], HasSubstr(results[i]["id"].get<std::string>()));
  }
  EXPECT_THAT(lines[1], HasSubstr("-0.4200 ± 0.0010"));
  EXPECT_THAT(lines[2], HasSubstr("307.2"));
  EXPECT_THAT(results_table(json::array()), HasSubstr("no"));  // says there is nothing
}

TEST(MeasurementText, StartedAndSummary) {
  const json started = {{"class", "MEASUREMENT"},
                        {"event", "started"},
                        {"id", "m1"},
                        {"kind", "gyro"},
                        {"started", "2025-03-01T10:15:02Z"},
                        {"alpha_s", 307.2},
                        {"note", "setting 1"}};
  const std::string s = started_text(started);
  EXPECT_THAT(s, HasSubstr("m1"));
  EXPECT_THAT(s, HasSubstr("alpha_s 307.2"));
  EXPECT_THAT(s, HasSubstr("setting 1"));
  json summary = frame(453.0, 0.0, 0.08114, "converged");
  summary.update({{"class", "SUMMARY"}, {"id", "m1"}, {"kind", "gyro"}, {"end", "stopped"}, {"frames", 11325}});
  const std::string text = summary_text(summary);
  EXPECT_THAT(text, HasSubstr("0.08114 ± 0.00042"));
  EXPECT_THAT(text, HasSubstr("453"));
  summary.erase("mean");
  EXPECT_THAT(summary_text(summary), HasSubstr("not determined"));
}

TEST(ExportRolesTest, TheRequestCarriesListedIdsAndNamedRoles) {
  ExportRoles named;
  named.gyro1 = "c-gyro";
  named.azimuth = "e-azimuth";
  EXPECT_EQ(export_request({"a-tape", "b-gyro"}, named, true), json({{"class", "EXPORT"},
                                                                     {"ids", {"a-tape", "b-gyro"}},
                                                                     {"gyro1", "c-gyro"},
                                                                     {"azimuth", "e-azimuth"},
                                                                     {"allow_mixed_scale", true}}));
  EXPECT_EQ(export_request({}, {}, false), json({{"class", "EXPORT"}}));
}

TEST(ExportRolesTest, TheReportSaysWhatWasMarkedPassedOverAndMissing) {
  const json reply = {{"sources", {{"gyro1", "b-gyro"}, {"azimuth", "e-azimuth"}, {"tape_zero", "a-tape"}}},
                      {"missing", {"w1k", "w2k"}},
                      {"marked", {{"gyro1", "not converged (state estimating)"}}},
                      {"skipped", {"d-track (tracking): no w1k"}},
                      {"notes", {"results read with different [scale] settings (allowed)"}}};
  const std::string text = export_report(reply);
  EXPECT_THAT(text,
              HasSubstr("  tape_zero a-tape\n  gyro1     b-gyro   MARKED: named despite the checks: not converged"));
  EXPECT_THAT(text, HasSubstr("  azimuth   e-azimuth\n"));
  EXPECT_THAT(text, HasSubstr("missing   w1k, w2k"));
  EXPECT_THAT(text, HasSubstr("not used  d-track (tracking): no w1k (name it for its role"));
  EXPECT_THAT(text, HasSubstr("note      results read with different [scale] settings"));
  EXPECT_EQ(export_report(json::object()), "");
}

TEST(MeasurementText, ReadingsOfATrackingResult) {
  json r = {{"readings", 16},
            {"readings_rejected", 1},
            {"w1k", 0.0133061},
            {"w1k_sigma", 1.1e-5},
            {"w1k_source", "readings"},
            {"readings_mean", 307.0987},
            {"readings_mean_sigma", 0.0023}};
  const std::string text = readings_text(r);
  EXPECT_THAT(text, HasSubstr("16 circle readings (1 left out as blunders): w1k 0.013306 ± 0.000011 rad/s"));
  EXPECT_THAT(text, HasSubstr("tracking mean 307.0987 ± 0.0023 gon"));
  EXPECT_EQ(metadata_text(r), "");  // a fitted w1k is not an entered one
  json few = {{"readings", 6}, {"readings_reason", "6 readings, need at least 12"}};
  EXPECT_EQ(readings_text(few), "6 circle readings: w1k not yet: 6 readings, need at least 12");
  EXPECT_EQ(readings_text(json::object()), "no circle readings");
}

}  // namespace
}  // namespace gyrod::tools::gyroctl
