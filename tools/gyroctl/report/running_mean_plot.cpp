// The running mean ± sigma as gyrod reported it at each journal sync point (FIT lines),
// the target band (the final mean ± fit.target_sigma_incr) and the moment "you may
// stop" came on (the first FIT line in state "converged").
#include <algorithm>
#include <cmath>

#include "tools/gyroctl/record_fields.hpp"
#include "tools/gyroctl/report/page_style.hpp"
#include "tools/gyroctl/report/plots.hpp"
#include "tools/gyroctl/text_format.hpp"

namespace gyrod::tools::gyroctl::report {

void draw_running_mean_plot(cairo_t* cr, const Rect& where, const MeasurementJournal& journal,
                            const MeasurementAnalysis& a) {
  const auto final_mean = number(journal.result(), "mean");
  const double centre = final_mean ? *final_mean : (a.running.empty() ? 0.0 : a.running.back().mean_incr);
  double half = 4.0 * a.target_sigma_incr;
  if (!a.running.empty()) half = std::max(half, 4.0 * a.running.back().sigma_incr);
  PlotFrame frame(cr, where, time_axis(std::max(a.span_s, a.running.empty() ? 0.0 : a.running.back().t_s)),
                  Axis{centre - half, centre + half, "running mean [incr]"}, "Running mean ± sigma and the target");
  frame.draw_axes();
  frame.clip();
  const Rect& area = frame.area();
  if (final_mean) {  // the target band
    set_colour(cr, style::kTarget, 0.10);
    cairo_rectangle(cr, area.x, frame.py(centre + a.target_sigma_incr), area.width,
                    frame.py(centre - a.target_sigma_incr) - frame.py(centre + a.target_sigma_incr));
    cairo_fill(cr);
    set_colour(cr, style::kTarget);
    cairo_set_line_width(cr, 0.6);
    const double dash[] = {3.0, 2.0};
    cairo_set_dash(cr, dash, 2, 0);
    for (const double y : {centre - a.target_sigma_incr, centre + a.target_sigma_incr}) {
      cairo_move_to(cr, area.x, frame.py(y));
      cairo_line_to(cr, area.x + area.width, frame.py(y));
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  if (!a.running.empty()) {  // the sigma band, then the mean
    set_colour(cr, style::kBand);
    cairo_move_to(cr, frame.px(a.running.front().t_s),
                  frame.py(a.running.front().mean_incr + a.running.front().sigma_incr));
    for (const auto& p : a.running) cairo_line_to(cr, frame.px(p.t_s), frame.py(p.mean_incr + p.sigma_incr));
    for (auto it = a.running.rbegin(); it != a.running.rend(); ++it) {
      cairo_line_to(cr, frame.px(it->t_s), frame.py(it->mean_incr - it->sigma_incr));
    }
    cairo_close_path(cr);
    cairo_fill(cr);
    set_colour(cr, style::kFit);
    cairo_set_line_width(cr, 0.9);
    cairo_move_to(cr, frame.px(a.running.front().t_s), frame.py(a.running.front().mean_incr));
    for (const auto& p : a.running) cairo_line_to(cr, frame.px(p.t_s), frame.py(p.mean_incr));
    cairo_stroke(cr);
  }
  if (a.converged_at_s) {
    set_colour(cr, style::kTarget);
    cairo_set_line_width(cr, 0.9);
    cairo_move_to(cr, frame.px(*a.converged_at_s), area.y);
    cairo_line_to(cr, frame.px(*a.converged_at_s), area.y + area.height);
    cairo_stroke(cr);
    set_font(cr, Font::sans_bold, style::kSmallPt);
    draw_text(cr, frame.px(*a.converged_at_s) + 2.5, area.y + area.height - 4,
              "you may stop: t = " + duration_text(*a.converged_at_s));
  }
  frame.unclip();
  frame.legend(0, "running mean", style::kFit.r, style::kFit.g, style::kFit.b);
  frame.legend(1, "± sigma", style::kBand.r * 0.8, style::kBand.g * 0.8, style::kBand.b * 0.9);
  frame.legend(2,
               "target ± " + fixed(a.target_sigma_incr, decimals_for_sigma(a.target_sigma_incr)) + " incr" +
                   (a.target_from_journal ? "" : " (gyrod's default)"),
               style::kTarget.r, style::kTarget.g, style::kTarget.b, true);
  if (a.running.empty()) frame.note(0, "no running mean in the journal (no FIT line with a mean)");
}

}  // namespace gyrod::tools::gyroctl::report
