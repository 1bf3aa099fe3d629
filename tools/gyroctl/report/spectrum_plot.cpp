// The amplitude spectrum of the samples minus the main term: the overtone's peak, the
// noise floor, and anything the model does not know (a vibration, a flicker).
#include <algorithm>
#include <cmath>

#include "tools/gyroctl/record_fields.hpp"
#include "tools/gyroctl/report/page_style.hpp"
#include "tools/gyroctl/report/plots.hpp"
#include "tools/gyroctl/text_format.hpp"

namespace gyrod::tools::gyroctl::report {

void draw_spectrum_plot(cairo_t* cr, const Rect& where, const MeasurementJournal& journal,
                        const MeasurementAnalysis& a) {
  const auto& w = a.spectrum_omega_rad_s;
  const auto& amp = a.spectrum_amplitude_incr;
  double lo = 1e-6;
  double hi = 1.0;
  if (!amp.empty()) {
    std::vector<double> positive;
    for (const double v : amp) {
      if (v > 0) positive.push_back(v);
    }
    if (!positive.empty()) {
      std::sort(positive.begin(), positive.end());
      lo = std::max(positive.front(), positive[positive.size() / 100]) * 0.5;
      hi = positive.back() * 2.0;
    }
  }
  const double w_max = w.empty() ? 80.0 : w.back();
  PlotFrame frame(cr, where, Axis{0.0, w_max, "angular frequency [rad/s]"}, Axis{lo, hi, "amplitude [incr]", 1.0, true},
                  "Spectrum of the samples minus the main term");
  frame.draw_axes();
  frame.clip();
  if (!w.empty()) {
    set_colour(cr, style::kFit);
    cairo_set_line_width(cr, 0.5);
    cairo_move_to(cr, frame.px(w.front()), frame.py(std::max(amp.front(), lo)));
    for (std::size_t i = 1; i < w.size(); ++i) cairo_line_to(cr, frame.px(w[i]), frame.py(std::max(amp[i], lo)));
    cairo_stroke(cr);
  }
  const auto omega2 = number(journal.result(), "omega2");
  if (omega2) {
    set_colour(cr, style::kOvertone);
    cairo_set_line_width(cr, 0.6);
    const double dash[] = {2.0, 2.0};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_move_to(cr, frame.px(*omega2), frame.area().y + 10);
    cairo_line_to(cr, frame.px(*omega2), frame.area().y + frame.area().height);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    set_font(cr, Font::sans, style::kSmallPt);
    draw_text(cr, frame.px(*omega2) + 2, frame.area().y + 8, "ω2 = " + fixed(*omega2, 4) + " rad/s (fit)");
  }
  frame.unclip();
  if (w.empty()) {
    frame.note(0, a.has_model ? "too few samples for a spectrum" : a.refit_note);
  } else {
    frame.note(omega2 ? 1 : 0, "Welch/Hann, Δω " + fixed(a.spectrum_resolution_rad_s, 3) + " rad/s");
  }
}

}  // namespace gyrod::tools::gyroctl::report
