// The residuals of the full fit against time: their band, the frames the robust loss
// rejected (red), the frames without a reading (ticks at the bottom), and the verdict.
#include <cmath>
#include <numbers>

#include "tools/gyroctl/report/page_style.hpp"
#include "tools/gyroctl/report/plots.hpp"
#include "tools/gyroctl/text_format.hpp"

namespace gyrod::tools::gyroctl::report {

void draw_residual_plot(cairo_t* cr, const Rect& where, const MeasurementJournal&, const MeasurementAnalysis& a) {
  // The range of the used residuals; rejected ones beyond it are drawn at the edge.
  std::vector<double> used;
  for (std::size_t i = 0; i < a.residual_incr.size(); ++i) {
    if (a.flags[i] != core::fit::SampleFlag::rejected) used.push_back(a.residual_incr[i]);
  }
  double lo = 0;
  double hi = 0;
  range_of(used, 0.08, lo, hi);
  const double extent = std::max(std::abs(lo), std::abs(hi));
  PlotFrame frame(cr, where, time_axis(a.span_s), Axis{-extent, extent, "residual [incr]"}, "Residuals of the fit");
  frame.draw_axes();
  frame.clip();
  set_colour(cr, style::kData);
  draw_envelope(cr, frame, a.t_s, a.residual_incr);
  set_colour(cr, style::kAxis);
  cairo_set_line_width(cr, 0.4);
  cairo_move_to(cr, frame.area().x, frame.py(0));
  cairo_line_to(cr, frame.area().x + frame.area().width, frame.py(0));
  cairo_stroke(cr);
  // Rejected frames: a red cross each (at the edge when beyond the range).
  set_colour(cr, style::kAttention);
  cairo_set_line_width(cr, 0.6);
  for (std::size_t i = 0; i < a.residual_incr.size(); ++i) {
    if (a.flags[i] != core::fit::SampleFlag::rejected) continue;
    const double x = frame.px(a.t_s[i]);
    const double y = frame.py(std::clamp(a.residual_incr[i], -extent * 0.97, extent * 0.97));
    cairo_move_to(cr, x - 1.6, y - 1.6);
    cairo_line_to(cr, x + 1.6, y + 1.6);
    cairo_move_to(cr, x - 1.6, y + 1.6);
    cairo_line_to(cr, x + 1.6, y - 1.6);
  }
  cairo_stroke(cr);
  // Frames without a reading: short ticks along the bottom.
  set_colour(cr, style::kAttention, 0.6);
  const double bottom = frame.area().y + frame.area().height;
  for (const double t : a.unread_t_s) {
    cairo_move_to(cr, frame.px(t), bottom);
    cairo_line_to(cr, frame.px(t), bottom - 4);
  }
  cairo_stroke(cr);
  frame.unclip();
  frame.legend(0, "residual (range per column)", style::kData.r, style::kData.g, style::kData.b);
  if (a.rejected > 0) {
    frame.legend(1, std::to_string(a.rejected) + " rejected by the robust loss", style::kAttention.r,
                 style::kAttention.g, style::kAttention.b, false, true);
  }
  if (!a.unread_t_s.empty()) {
    frame.legend(a.rejected > 0 ? 2 : 1, std::to_string(a.unread_t_s.size()) + " frames without a reading (ticks)",
                 style::kAttention.r, style::kAttention.g, style::kAttention.b);
  }
  if (a.residual_rms_incr) frame.note(0, "RMS " + fixed(*a.residual_rms_incr, 5) + " incr");
  if (!a.has_model) frame.note(0, a.refit_note);
}

}  // namespace gyrod::tools::gyroctl::report
