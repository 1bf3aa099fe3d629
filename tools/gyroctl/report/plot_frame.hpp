#pragma once
// One plot's frame: the data ranges mapped onto a rectangle of the page, the axes
// with round-number ticks and their labels (units in the axis label), a title line
// above, and a clip to the data area. Linear or logarithmic (decades) axes. Every plot
// kind of the report draws into one of these.

#include <string>
#include <vector>

#include <cairo.h>

namespace gyrod::tools::gyroctl::report {

struct Rect {
  double x = 0, y = 0, width = 0, height = 0;
};

struct Axis {
  double lo = 0.0;
  double hi = 1.0;
  std::string label;   ///< with its unit, e.g. "t [min]"
  double scale = 1.0;  ///< data unit per displayed unit (60: data in s, ticks in min)
  bool log = false;    ///< decades (lo, hi > 0)
};

/// Round-number tick positions in [lo, hi], about `count` of them.
[[nodiscard]] std::vector<double> nice_ticks(double lo, double hi, int count);
/// A tick label with the decimals the step needs ("0.5", "120", "-0.002", "1e-05").
[[nodiscard]] std::string tick_text(double value, double step);

class PlotFrame {
 public:
  /// `outer` holds everything (title, tick labels, axis labels); the data area is inside.
  PlotFrame(cairo_t* cr, const Rect& outer, Axis x, Axis y, std::string title);

  [[nodiscard]] double px(double x) const;  ///< data x to page x
  [[nodiscard]] double py(double y) const;  ///< data y to page y
  [[nodiscard]] const Rect& area() const { return area_; }
  [[nodiscard]] const Axis& x_axis() const { return x_; }
  [[nodiscard]] const Axis& y_axis() const { return y_; }

  /// Axes, ticks, labels and the title.
  void draw_axes() const;
  /// Restricts drawing to the data area until unclip().
  void clip() const;
  void unclip() const;
  /// A small legend line at the top right of the data area, `row` from the top.
  void legend(int row, const std::string& text, double r, double g, double b, bool dashed = false,
              bool marker = false) const;
  /// A note in small type at the top left of the data area, `row` from the top.
  void note(int row, const std::string& text) const;

 private:
  cairo_t* cr_;
  Rect outer_;
  Rect area_;
  Axis x_;
  Axis y_;
  std::string title_;
};

/// Draws y(t) of many samples as a band: per device column the range of its samples
/// (min to max), which shows the swing and its noise at any density in constant size.
/// With fewer samples than columns, small dots.
void draw_envelope(cairo_t* cr, const PlotFrame& frame, const std::vector<double>& x, const std::vector<double>& y);
/// A curve f(x) sampled at each quarter column.
template <class F>
void draw_curve(cairo_t* cr, const PlotFrame& frame, F&& f) {
  const Rect& a = frame.area();
  const int steps = static_cast<int>(a.width * 4);
  const double lo = frame.x_axis().lo;
  const double hi = frame.x_axis().hi;
  bool started = false;
  for (int i = 0; i <= steps; ++i) {
    const double x = lo + (hi - lo) * i / steps;
    const double y = f(x);
    if (!(y == y)) {
      started = false;
      continue;
    }
    if (started) {
      cairo_line_to(cr, frame.px(x), frame.py(y));
    } else {
      cairo_move_to(cr, frame.px(x), frame.py(y));
      started = true;
    }
  }
  cairo_stroke(cr);
}

/// lo..hi of `values` widened by `pad` (a fraction) on both sides; (-1, 1) if empty.
void range_of(const std::vector<double>& values, double pad, double& lo, double& hi);

}  // namespace gyrod::tools::gyroctl::report

namespace gyrod::tools::gyroctl::report {
/// The time axis of a measurement from 0 to `span_s`: in s up to 10 min, else in min.
[[nodiscard]] Axis time_axis(double span_s);
}  // namespace gyrod::tools::gyroctl::report
