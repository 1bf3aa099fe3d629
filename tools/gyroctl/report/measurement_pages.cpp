#include "tools/gyroctl/report/measurement_pages.hpp"

#include <array>

#include "tools/gyroctl/record_fields.hpp"
#include "tools/gyroctl/report/measurement_facts.hpp"
#include "tools/gyroctl/report/page_style.hpp"
#include "tools/gyroctl/report/plots.hpp"
#include "tools/gyroctl/report/table_drawing.hpp"
#include "tools/gyroctl/results_table.hpp"
#include "tools/gyroctl/text_format.hpp"

namespace gyrod::tools::gyroctl::report {

namespace {

using style::kMarginPt;
constexpr double kGap = 12.0;

using PlotFunction = void (*)(cairo_t*, const Rect&, const MeasurementJournal&, const MeasurementAnalysis&);

struct PlotKind {
  const char* name;
  PlotFunction draw;
  double width_pt;
  double height_pt;
};

// Sizes on the page (and of the figure files).
constexpr PlotKind kSwing{"swing", draw_swing_plot, style::kContentWidthPt, 225};
constexpr PlotKind kResiduals{"residuals", draw_residual_plot, style::kContentWidthPt, 165};
constexpr PlotKind kRunningMean{"running-mean", draw_running_mean_plot, style::kContentWidthPt, 190};
constexpr PlotKind kOvertone{"overtone", draw_overtone_plot, (style::kContentWidthPt - kGap) / 2, 165};
constexpr PlotKind kSpectrum{"spectrum", draw_spectrum_plot, (style::kContentWidthPt - kGap) / 2, 165};

double result_line(cairo_t* cr, double y, const MeasurementJournal& j) {
  const auto header = result_columns_header();
  const auto cells = result_columns(j.result());
  TableRow h(header.begin(), header.end() - 1);  // the note gets its own line
  TableRow row(cells.begin(), cells.end() - 1);
  y = draw_table(cr, kMarginPt, y, style::kContentWidthPt, h, {row});
  const std::string state = state_words(text(j.result(), "state"));
  set_font(cr, Font::sans_bold, 10.0);
  const bool converged = text(j.result(), "state") == "converged";
  set_colour(cr, converged ? style::kTarget : style::kAttention);
  draw_text(cr, kMarginPt, y + 3, state);
  set_colour(cr, style::kInk);
  return y + 16;
}

}  // namespace

double draw_page_title(cairo_t* cr, const std::string& title, const std::string& subtitle) {
  set_colour(cr, style::kInk);
  set_font(cr, Font::sans_bold, style::kTitlePt);
  double y = kMarginPt + 4;
  draw_text(cr, kMarginPt, y, fit_text(cr, title, style::kContentWidthPt));
  y += 14;
  set_font(cr, Font::sans, style::kTextPt);
  y = draw_wrapped(cr, kMarginPt, y, style::kContentWidthPt, subtitle, style::kLineGapPt);
  set_colour(cr, style::kAxis);
  cairo_set_line_width(cr, 0.5);
  cairo_move_to(cr, kMarginPt, y - 6);
  cairo_line_to(cr, kMarginPt + style::kContentWidthPt, y - 6);
  cairo_stroke(cr);
  set_colour(cr, style::kInk);
  return y + 6;
}

void add_measurement_pages(ReportDocument& document, std::shared_ptr<const MeasurementReport> m) {
  const std::string id = m->journal.id;
  for (const PlotKind* kind : {&kSwing, &kResiduals, &kRunningMean, &kOvertone, &kSpectrum}) {
    document.figures.push_back(
        {id + "-" + kind->name, kind->width_pt, kind->height_pt,
         [m, draw = kind->draw](cairo_t* cr, const Rect& where) { draw(cr, where, m->journal, m->analysis); }});
  }
  document.pages.push_back(
      {id + "-page-1", [m](cairo_t* cr, const PageContext& page) {
         double y = draw_page_title(cr, measurement_title(m->journal), measurement_subtitle(m->journal));
         y = result_line(cr, y, m->journal);
         for (const PlotKind* kind : {&kSwing, &kResiduals, &kRunningMean}) {
           kind->draw(cr, Rect{kMarginPt, y, kind->width_pt, kind->height_pt}, m->journal, m->analysis);
           y += kind->height_pt + kGap;
         }
         if (!m->analysis.verdict.empty()) {
           set_font(cr, Font::sans, style::kTextPt);
           draw_wrapped(cr, kMarginPt, y, style::kContentWidthPt, "Model adequacy: " + m->analysis.verdict,
                        style::kLineGapPt);
         }
         draw_footer(cr, page);
       }});
  document.pages.push_back(
      {id + "-page-2", [m](cairo_t* cr, const PageContext& page) {
         const MeasurementJournal& j = m->journal;
         const MeasurementAnalysis& a = m->analysis;
         double y = draw_page_title(cr, measurement_title(j) + " (continued)", measurement_subtitle(j));
         kOvertone.draw(cr, Rect{kMarginPt, y, kOvertone.width_pt, kOvertone.height_pt}, j, a);
         kSpectrum.draw(cr, Rect{kMarginPt + kOvertone.width_pt + kGap, y, kSpectrum.width_pt, kSpectrum.height_pt}, j,
                        a);
         y += kOvertone.height_pt + kGap + 6;
         y = draw_heading(cr, kMarginPt, y, "Fit parameters (gyrod's final fit, 1 sigma)");
         y = draw_table(cr, kMarginPt, y, style::kContentWidthPt, {"parameter", "value ± sigma", "unit"},
                        parameter_rows(j, a)) +
             6;
         constexpr double kKey = 112;
         y = draw_heading(cr, kMarginPt, y, "State");
         y = draw_key_values(cr, kMarginPt, y, style::kContentWidthPt, kKey, state_rows(j, a)) + 6;
         y = draw_heading(cr, kMarginPt, y, "Frames and readout");
         y = draw_key_values(cr, kMarginPt, y, style::kContentWidthPt, kKey, frame_rows(j, a)) + 6;
         y = draw_heading(cr, kMarginPt, y, "Metadata");
         y = draw_key_values(cr, kMarginPt, y, style::kContentWidthPt, kKey, metadata_rows(j)) + 6;
         const auto events = event_rows(j);
         const double bottom = style::kPageHeightPt - kMarginPt - 10;
         if (!events.empty() && y < bottom - 30) {
           y = draw_heading(cr, kMarginPt, y, "Journal events");
           std::vector<KeyValue> shown;
           for (const auto& e : events) {
             if (y + style::kLineGapPt * static_cast<double>(shown.size() + 2) > bottom) break;
             shown.push_back(e);
           }
           if (shown.empty()) {
             shown.push_back({"...", std::to_string(events.size()) + " in the journal (no room on this page)"});
           } else if (shown.size() < events.size()) {
             shown.back() = {"...", std::to_string(events.size() - shown.size() + 1) + " more in the journal"};
           }
           draw_key_values(cr, kMarginPt, y, style::kContentWidthPt, kKey, shown);
         }
         draw_footer(cr, page);
       }});
}

}  // namespace gyrod::tools::gyroctl::report
