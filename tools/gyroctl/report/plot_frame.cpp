#include "tools/gyroctl/report/plot_frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "tools/gyroctl/report/page_style.hpp"

namespace gyrod::tools::gyroctl::report {

namespace {

constexpr double kTitleHeight = 13.0;
constexpr double kBottomHeight = 22.0;  // tick labels and the x label
constexpr double kLeftWidth = 48.0;     // tick labels and the y label
constexpr double kRightWidth = 6.0;
constexpr double kTickLength = 3.0;

double transform(const Axis& a, double v) {
  if (a.log) return std::log10(std::max(v, 1e-300));
  return v;
}

std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> ticks;
  const int first = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
  const int last = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
  for (int k = first; k <= last; ++k) ticks.push_back(std::pow(10.0, k));
  if (ticks.size() < 3) {  // less than two decades: 2 and 5 as well
    std::vector<double> more;
    for (int k = first - 1; k <= last; ++k) {
      for (const double m : {1.0, 2.0, 5.0}) {
        const double v = m * std::pow(10.0, k);
        if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) more.push_back(v);
      }
    }
    return more;
  }
  return ticks;
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!(hi > lo) || count < 1 || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) {
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return ticks;
}

std::string tick_text(double value, double step) {
  char text[32];
  if (value == 0.0) return "0";
  const double a = std::abs(value);
  if (a >= 1e5 || a < 1e-3) {
    std::snprintf(text, sizeof text, "%.3g", value);
    return text;
  }
  const int decimals = step > 0 ? std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 6) : 3;
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

PlotFrame::PlotFrame(cairo_t* cr, const Rect& outer, Axis x, Axis y, std::string title)
    : cr_(cr), outer_(outer), x_(std::move(x)), y_(std::move(y)), title_(std::move(title)) {
  for (Axis* a : {&x_, &y_}) {
    if (a->log) {
      a->lo = std::max(a->lo, 1e-300);
      if (!(a->hi > a->lo)) a->hi = a->lo * 10;
    } else if (!(a->hi > a->lo)) {
      const double centre = std::isfinite(a->lo) ? a->lo : 0.0;
      a->lo = centre - 1;
      a->hi = centre + 1;
    }
  }
  area_ = {outer.x + kLeftWidth, outer.y + kTitleHeight, outer.width - kLeftWidth - kRightWidth,
           outer.height - kTitleHeight - kBottomHeight};
}

double PlotFrame::px(double x) const {
  const double lo = transform(x_, x_.lo);
  const double hi = transform(x_, x_.hi);
  return area_.x + (transform(x_, x) - lo) / (hi - lo) * area_.width;
}

double PlotFrame::py(double y) const {
  const double lo = transform(y_, y_.lo);
  const double hi = transform(y_, y_.hi);
  return area_.y + area_.height - (transform(y_, y) - lo) / (hi - lo) * area_.height;
}

void PlotFrame::draw_axes() const {
  cairo_save(cr_);
  set_colour(cr_, style::kAxis);
  cairo_set_line_width(cr_, 0.6);
  // Left and bottom axis lines only: the data speak, no box, no grid.
  cairo_move_to(cr_, area_.x, area_.y);
  cairo_line_to(cr_, area_.x, area_.y + area_.height);
  cairo_line_to(cr_, area_.x + area_.width, area_.y + area_.height);
  cairo_stroke(cr_);
  set_font(cr_, Font::sans, style::kTickPt);
  // x ticks
  const std::vector<double> xt = x_.log ? log_ticks(x_.lo, x_.hi) : [&] {
    std::vector<double> t;
    for (const double v :
         nice_ticks(x_.lo / x_.scale, x_.hi / x_.scale, std::max(3, static_cast<int>(area_.width / 60))))
      t.push_back(v * x_.scale);
    return t;
  }();
  const double x_step = xt.size() > 1 ? (xt[1] - xt[0]) / x_.scale : 1.0;
  for (const double v : xt) {
    const double x = px(v);
    cairo_move_to(cr_, x, area_.y + area_.height);
    cairo_line_to(cr_, x, area_.y + area_.height + kTickLength);
    cairo_stroke(cr_);
    draw_text(cr_, x, area_.y + area_.height + kTickLength + 7.5, tick_text(v / x_.scale, x_.log ? v : x_step),
              Align::centre);
  }
  // y ticks
  const std::vector<double> yt = y_.log ? log_ticks(y_.lo, y_.hi) : [&] {
    std::vector<double> t;
    for (const double v :
         nice_ticks(y_.lo / y_.scale, y_.hi / y_.scale, std::max(3, static_cast<int>(area_.height / 28))))
      t.push_back(v * y_.scale);
    return t;
  }();
  const double y_step = yt.size() > 1 ? (yt[1] - yt[0]) / y_.scale : 1.0;
  double widest = 0.0;
  for (const double v : yt) {
    const double y = py(v);
    cairo_move_to(cr_, area_.x, y);
    cairo_line_to(cr_, area_.x - kTickLength, y);
    cairo_stroke(cr_);
    widest = std::max(widest, draw_text(cr_, area_.x - kTickLength - 1.5, y + 2.5,
                                        tick_text(v / y_.scale, y_.log ? v : y_step), Align::right));
  }
  set_font(cr_, Font::sans, style::kLabelPt);
  set_colour(cr_, style::kInk);
  draw_text(cr_, area_.x + area_.width / 2, outer_.y + outer_.height - 1.5, x_.label, Align::centre);
  draw_text_upwards(cr_, std::max(outer_.x + 6.0, area_.x - kTickLength - 4.0 - widest - 4.0),
                    area_.y + area_.height / 2, y_.label);
  set_font(cr_, Font::sans_bold, style::kLabelPt);
  draw_text(cr_, outer_.x, outer_.y + 8.5, title_);
  cairo_restore(cr_);
}

void PlotFrame::clip() const {
  cairo_save(cr_);
  cairo_rectangle(cr_, area_.x, area_.y, area_.width, area_.height);
  cairo_clip(cr_);
}

void PlotFrame::unclip() const {
  cairo_restore(cr_);
}

void PlotFrame::legend(int row, const std::string& text, double r, double g, double b, bool dashed, bool marker) const {
  cairo_save(cr_);
  set_font(cr_, Font::sans, style::kSmallPt);
  const double y = area_.y + 8 + row * 9.0;
  const double right = area_.x + area_.width - 2;
  const double width = text_width(cr_, text);
  // A white backing so the legend reads over data.
  cairo_set_source_rgba(cr_, 1, 1, 1, 0.85);
  cairo_rectangle(cr_, right - width - 20, y - 7, width + 21, 9);
  cairo_fill(cr_);
  cairo_set_source_rgb(cr_, r, g, b);
  cairo_set_line_width(cr_, 1.0);
  if (dashed) {
    const double dash[] = {3.0, 2.0};
    cairo_set_dash(cr_, dash, 2, 0);
  }
  if (marker) {
    cairo_arc(cr_, right - width - 10, y - 2.5, 1.3, 0, 6.2832);
    cairo_fill(cr_);
  } else {
    cairo_move_to(cr_, right - width - 16, y - 2.5);
    cairo_line_to(cr_, right - width - 4, y - 2.5);
    cairo_stroke(cr_);
  }
  set_colour(cr_, style::kInk);
  draw_text(cr_, right, y, text, Align::right);
  cairo_restore(cr_);
}

void PlotFrame::note(int row, const std::string& text) const {
  cairo_save(cr_);
  set_font(cr_, Font::sans, style::kSmallPt);
  const double y = area_.y + 8 + row * 9.0;
  const std::string shown = fit_text(cr_, text, area_.width * 0.62);
  cairo_set_source_rgba(cr_, 1, 1, 1, 0.85);
  cairo_rectangle(cr_, area_.x + 2, y - 7, text_width(cr_, shown) + 4, 9);
  cairo_fill(cr_);
  set_colour(cr_, style::kInk);
  draw_text(cr_, area_.x + 4, y, shown);
  cairo_restore(cr_);
}

void draw_envelope(cairo_t* cr, const PlotFrame& frame, const std::vector<double>& x, const std::vector<double>& y) {
  const Rect& a = frame.area();
  const int columns = std::max(1, static_cast<int>(a.width * 2));  // half-point columns
  const std::size_t n = std::min(x.size(), y.size());
  if (n == 0) return;
  if (n < static_cast<std::size_t>(columns)) {
    for (std::size_t i = 0; i < n; ++i) {
      cairo_arc(cr, frame.px(x[i]), frame.py(y[i]), 0.7, 0, 6.2832);
      cairo_fill(cr);
    }
    return;
  }
  std::vector<double> lo(static_cast<std::size_t>(columns), std::numeric_limits<double>::infinity());
  std::vector<double> hi(static_cast<std::size_t>(columns), -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < n; ++i) {
    const double c = (frame.px(x[i]) - a.x) / a.width * columns;
    if (!(c >= 0) || c >= columns) continue;
    const auto k = static_cast<std::size_t>(c);
    lo[k] = std::min(lo[k], y[i]);
    hi[k] = std::max(hi[k], y[i]);
  }
  cairo_set_line_width(cr, a.width / columns * 1.05);
  for (int k = 0; k < columns; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (!(hi[i] >= lo[i])) continue;
    const double xc = a.x + (k + 0.5) * a.width / columns;
    const double top = frame.py(hi[i]);
    const double bottom = frame.py(lo[i]);
    cairo_move_to(cr, xc, bottom + 0.35);
    cairo_line_to(cr, xc, std::min(top - 0.35, bottom - 0.7));
  }
  cairo_stroke(cr);
}

void range_of(const std::vector<double>& values, double pad, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (const double v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(hi >= lo)) {
    lo = -1;
    hi = 1;
    return;
  }
  const double span = hi > lo ? hi - lo : std::max(1e-6, std::abs(lo) * 1e-3);
  lo -= pad * span;
  hi += pad * span;
}

}  // namespace gyrod::tools::gyroctl::report

namespace gyrod::tools::gyroctl::report {
Axis time_axis(double span_s) {
  const double hi = span_s > 0 ? span_s : 1.0;
  if (hi > 600.0) return Axis{0.0, hi, "t [min] since the measurement's first frame", 60.0};
  return Axis{0.0, hi, "t [s] since the measurement's first frame", 1.0};
}
}  // namespace gyrod::tools::gyroctl::report
