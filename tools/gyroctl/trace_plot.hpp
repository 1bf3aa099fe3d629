#pragma once
// A small text plot of the pointer's recent positions for `gyroctl watch`: time to the
// right, position up, a few rows; the running mean as a dashed line, the fitted curve
// as dots where no sample covers it, and a time axis below. Enough to see the swing,
// its turning points and a bump, at a glance and without graphics.

#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace gyrod::tools::gyroctl {

class TracePlot {
 public:
  /// Keeps points for up to `max_window_s` seconds.
  explicit TracePlot(double max_window_s = 900.0) : max_window_s_(max_window_s) {}

  /// A position at time `t_s` (s, increasing; an earlier time starts a new trace).
  void add(double t_s, double position_incr);
  void clear() { points_.clear(); }
  [[nodiscard]] bool empty() const { return points_.empty(); }

  /// The range of positions of a time bin (gyrod's HISTORY): both ends at `t_s`.
  void add_range(double t_s, double min_incr, double max_incr);

  struct Style {
    bool time_axis = false;               ///< two more lines: ticks and their times
    bool relative_time = false;           ///< label times as before the newest point ("-1:30"), not as t
    bool from_zero = false;               ///< a measurement shorter than the window starts at the left edge
    std::function<double(double)> curve;  ///< the fitted curve u(t), drawn as '.'; empty: none
  };

  /// `rows` lines of `width` characters showing the last `window_s` seconds; `mean`
  /// as a dashed line if it lies in the range (plus the time axis if asked). Empty
  /// without points.
  [[nodiscard]] std::vector<std::string> render(int width, int rows, double window_s,
                                                std::optional<double> mean_incr) const {
    return render(width, rows, window_s, mean_incr, Style{});
  }
  [[nodiscard]] std::vector<std::string> render(int width, int rows, double window_s, std::optional<double> mean_incr,
                                                const Style& style) const;

  /// "4:05" (t >= 60 s) or "45s"; with a sign when `signed_text`.
  [[nodiscard]] static std::string time_label(double t_s, bool signed_text);

 private:
  struct Point {
    double t_s;
    double position_incr;
  };
  double max_window_s_;
  std::deque<Point> points_;
};

}  // namespace gyrod::tools::gyroctl
