// A measurement at a glance for the set page: the swing and its fitted main term in a
// small box, no labels (the line beside it says what it is).
#include "tools/gyroctl/report/page_style.hpp"
#include "tools/gyroctl/report/plots.hpp"

namespace gyrod::tools::gyroctl::report {

void draw_thumbnail(cairo_t* cr, const Rect& where, const MeasurementAnalysis& a) {
  cairo_save(cr);
  set_colour(cr, style::kAxis);
  cairo_set_line_width(cr, 0.4);
  cairo_rectangle(cr, where.x, where.y, where.width, where.height);
  cairo_stroke(cr);
  cairo_rectangle(cr, where.x, where.y, where.width, where.height);
  cairo_clip(cr);
  double lo = 0;
  double hi = 0;
  range_of(a.u_incr, 0.08, lo, hi);
  // A frame whose data area is the box (the frame's margins are outside it).
  const Rect outer{where.x - 48.0, where.y - 13.0, where.width + 54.0, where.height + 35.0};
  const PlotFrame frame(cr, outer, Axis{0.0, a.span_s > 0 ? a.span_s : 1.0, ""}, Axis{lo, hi, ""}, "");
  set_colour(cr, style::kData);
  draw_envelope(cr, frame, a.t_s, a.u_incr);
  if (a.has_model) {
    set_colour(cr, style::kFit);
    cairo_set_line_width(cr, 0.7);
    draw_curve(cr, frame, [&](double t) { return main_term_at(a.model, t); });
  }
  cairo_restore(cr);
}

}  // namespace gyrod::tools::gyroctl::report
