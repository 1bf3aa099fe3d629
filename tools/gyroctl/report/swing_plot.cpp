// The swing: every sample against time (as a band per column), the fitted main term
// b + d t + A e^{lam t} cos(w t + phi) and the mean b.
#include <algorithm>

#include "tools/gyroctl/record_fields.hpp"
#include "tools/gyroctl/report/page_style.hpp"
#include "tools/gyroctl/report/plots.hpp"

namespace gyrod::tools::gyroctl::report {

void draw_swing_plot(cairo_t* cr, const Rect& where, const MeasurementJournal& journal, const MeasurementAnalysis& a) {
  double lo = 0;
  double hi = 0;
  range_of(a.u_incr, 0.06, lo, hi);
  hi += 0.14 * (hi - lo);  // headroom for the legend, so that it hides no turning point
  PlotFrame frame(cr, where, time_axis(a.span_s), Axis{lo, hi, "position [incr]"},
                  "Pointer position and the fitted oscillation");
  frame.draw_axes();
  frame.clip();
  set_colour(cr, style::kData);
  draw_envelope(cr, frame, a.t_s, a.u_incr);
  const auto mean = number(journal.result(), "mean");
  if (mean) {
    set_colour(cr, style::kFit);
    cairo_set_line_width(cr, 0.6);
    const double dash[] = {4.0, 3.0};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_move_to(cr, frame.area().x, frame.py(*mean));
    cairo_line_to(cr, frame.area().x + frame.area().width, frame.py(*mean));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  if (a.has_model) {
    set_colour(cr, style::kFit);
    cairo_set_line_width(cr, 0.9);
    const double t_end = a.t_s.empty() ? 0.0 : a.t_s.back();
    draw_curve(cr, frame, [&](double t) { return t <= t_end ? main_term_at(a.model, t) : std::nan(""); });
  }
  frame.unclip();
  frame.legend(0, "samples (range per column)", style::kData.r, style::kData.g, style::kData.b);
  if (a.has_model) frame.legend(1, "fitted main term", style::kFit.r, style::kFit.g, style::kFit.b);
  if (mean) frame.legend(2, "mean b (result)", style::kFit.r, style::kFit.g, style::kFit.b, true);
  if (!a.has_model) frame.note(0, a.refit_note);
}

}  // namespace gyrod::tools::gyroctl::report
