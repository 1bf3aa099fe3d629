#pragma once
// A small text plot of the pointer's recent positions for `gyroctl watch`: time to the
// right, position up, a few rows; the running mean as a dashed line. Enough to see the
// swing, its turning points and a bump, at a glance and without graphics.

#include <deque>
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

  /// `rows` lines of `width` characters showing the last `window_s` seconds; `mean`
  /// as a dashed line if it lies in the range. Empty without points.
  [[nodiscard]] std::vector<std::string> render(int width, int rows, double window_s,
                                                std::optional<double> mean_incr) const;

 private:
  struct Point {
    double t_s;
    double position_incr;
  };
  double max_window_s_;
  std::deque<Point> points_;
};

}  // namespace gyrod::tools::gyroctl
