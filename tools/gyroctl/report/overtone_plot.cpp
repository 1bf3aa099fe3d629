// The overtone, which is too fast and small to see in the swing: a few seconds of the
// samples minus the fitted main term, with the fitted overtone A2 e^{lam2 t} cos(w2 t + phi2).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "tools/gyroctl/report/page_style.hpp"
#include "tools/gyroctl/report/plots.hpp"

namespace gyrod::tools::gyroctl::report {

void draw_overtone_plot(cairo_t* cr, const Rect& where, const MeasurementJournal&, const MeasurementAnalysis& a) {
  const bool overtone = a.has_model && a.model.overtone.amplitude_incr != 0.0 && a.model.overtone.omega_rad_s > 0;
  // About 8 overtone periods (or 10 s) in the middle of the measurement.
  const double window_s = overtone ? 8.0 * 2.0 * std::numbers::pi / a.model.overtone.omega_rad_s : 10.0;
  const double middle = a.t_s.empty() ? 0.0 : 0.5 * (a.t_s.front() + a.t_s.back());
  const double t0 = std::max(a.t_s.empty() ? 0.0 : a.t_s.front(), middle - window_s / 2);
  const double t1 = t0 + window_s;
  std::vector<double> t;
  std::vector<double> r;
  if (a.has_model) {
    for (std::size_t i = 0; i < a.t_s.size(); ++i) {
      if (a.t_s[i] < t0 || a.t_s[i] > t1) continue;
      t.push_back(a.t_s[i]);
      r.push_back(a.main_residual_incr[i]);
    }
  }
  double lo = 0;
  double hi = 0;
  range_of(r, 0.1, lo, hi);
  PlotFrame frame(cr, where, Axis{t0, t1, "t [s]"}, Axis{lo, hi, "samples - main term [incr]"},
                  "Overtone: samples minus the main term");
  frame.draw_axes();
  frame.clip();
  set_colour(cr, style::kData);
  for (std::size_t i = 0; i < t.size(); ++i) {
    cairo_arc(cr, frame.px(t[i]), frame.py(r[i]), 1.0, 0, 2 * std::numbers::pi);
    cairo_fill(cr);
  }
  if (overtone) {
    set_colour(cr, style::kOvertone);
    cairo_set_line_width(cr, 0.9);
    draw_curve(cr, frame, [&](double x) { return a.model.overtone.at(x); });
  }
  frame.unclip();
  frame.legend(0, "samples", style::kData.r, style::kData.g, style::kData.b, false, true);
  if (overtone) {
    frame.legend(1, "fitted overtone", style::kOvertone.r, style::kOvertone.g, style::kOvertone.b);
  } else {
    frame.note(0, a.has_model ? "no overtone in the fit" : a.refit_note);
  }
}

}  // namespace gyrod::tools::gyroctl::report
