#include "tools/gyroctl/trace_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

namespace gyrod::tools::gyroctl {

void TracePlot::add(double t_s, double position_incr) {
  if (!std::isfinite(t_s) || !std::isfinite(position_incr)) return;
  if (!points_.empty() && t_s < points_.back().t_s) points_.clear();
  points_.push_back({t_s, position_incr});
  while (!points_.empty() && points_.front().t_s < t_s - max_window_s_) points_.pop_front();
}

void TracePlot::add_range(double t_s, double min_incr, double max_incr) {
  add(t_s, min_incr);
  if (max_incr != min_incr) add(t_s, max_incr);
}

std::string TracePlot::time_label(double t_s, bool signed_text) {
  const bool negative = t_s < 0;
  const auto s = static_cast<long>(std::lround(std::abs(t_s)));
  char text[32];
  if (s >= 60) {
    std::snprintf(text, sizeof text, "%s%ld:%02ld", negative ? "-" : (signed_text ? "+" : ""), s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%s%lds", negative ? "-" : (signed_text && s > 0 ? "+" : ""), s);
  }
  return text;
}

std::vector<std::string> TracePlot::render(int width, int rows, double window_s, std::optional<double> mean_incr,
                                           const Style& style) const {
  std::vector<std::string> out;
  if (points_.empty() || rows < 2) return out;
  constexpr int kLabel = 9;  // "+12.345 |"
  const int columns = width - kLabel - 1;
  if (columns < 10) return out;
  const double t_last = points_.back().t_s;
  // Early in a measurement the trace grows from t = 0 at the left, like a chart recorder.
  const double t_end = style.from_zero && t_last < window_s ? window_s : t_last;
  const double t_begin = t_end - window_s;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const auto& p : points_) {
    if (p.t_s < t_begin) continue;
    lo = std::min(lo, p.position_incr);
    hi = std::max(hi, p.position_incr);
  }
  if (!(hi >= lo)) return out;
  if (hi - lo < 1e-3) {  // a pointer at rest: centre it
    lo -= 5e-4;
    hi += 5e-4;
  }
  const auto row_of = [&](double x) {
    const int r = static_cast<int>(std::lround((hi - x) / (hi - lo) * (rows - 1)));
    return std::clamp(r, 0, rows - 1);
  };
  std::vector<std::string> grid(static_cast<std::size_t>(rows), std::string(static_cast<std::size_t>(columns), ' '));
  if (mean_incr && *mean_incr >= lo && *mean_incr <= hi) {
    std::string& line = grid[static_cast<std::size_t>(row_of(*mean_incr))];
    for (std::size_t c = 0; c < line.size(); c += 2) line[c] = '-';
  }
  // One mark per column: the positions of that column's time bin, min to max.
  std::vector<double> bin_lo(static_cast<std::size_t>(columns), std::numeric_limits<double>::infinity());
  std::vector<double> bin_hi(static_cast<std::size_t>(columns), -std::numeric_limits<double>::infinity());
  for (const auto& p : points_) {
    if (p.t_s < t_begin) continue;
    const int c = std::clamp(static_cast<int>(std::floor((p.t_s - t_begin) / window_s * columns)), 0, columns - 1);
    bin_lo[static_cast<std::size_t>(c)] = std::min(bin_lo[static_cast<std::size_t>(c)], p.position_incr);
    bin_hi[static_cast<std::size_t>(c)] = std::max(bin_hi[static_cast<std::size_t>(c)], p.position_incr);
  }
  if (style.curve) {  // the fit under the samples: '.' where no sample is drawn
    for (int c = 0; c < columns; ++c) {
      const double u = style.curve(t_begin + (c + 0.5) * window_s / columns);
      if (!std::isfinite(u) || u < lo || u > hi) continue;
      grid[static_cast<std::size_t>(row_of(u))][static_cast<std::size_t>(c)] = '.';
    }
  }
  for (int c = 0; c < columns; ++c) {
    if (!(bin_hi[static_cast<std::size_t>(c)] >= bin_lo[static_cast<std::size_t>(c)])) continue;
    const int top = row_of(bin_hi[static_cast<std::size_t>(c)]);
    const int bottom = row_of(bin_lo[static_cast<std::size_t>(c)]);
    for (int r = top; r <= bottom; ++r) grid[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = '*';
  }
  for (int r = 0; r < rows; ++r) {
    char label[32] = "";
    if (r == 0 || r == rows - 1) {
      std::snprintf(label, sizeof label, "%+8.3f", r == 0 ? hi : lo);
    }
    char prefix[40];
    std::snprintf(prefix, sizeof prefix, "%8s |", label);
    out.push_back(prefix + grid[static_cast<std::size_t>(r)]);
  }
  if (style.time_axis) {
    // Ticks at round times, far enough apart for their labels.
    constexpr std::array<double, 12> kSteps = {5, 10, 15, 30, 60, 120, 300, 600, 900, 1800, 3600, 7200};
    double step = kSteps.back();
    for (const double s : kSteps) {
      if (s / window_s * columns >= 6.5) {
        step = s;
        break;
      }
    }
    const double origin = style.relative_time ? t_end : 0.0;
    std::string axis(static_cast<std::size_t>(columns), '-');
    std::string labels(static_cast<std::size_t>(columns) + 8, ' ');
    std::size_t free_from = 0;
    for (double t = std::ceil((t_begin - origin) / step) * step; t <= t_end - origin + 1e-9; t += step) {
      const int c =
          std::clamp(static_cast<int>(std::floor((t + origin - t_begin) / window_s * columns)), 0, columns - 1);
      axis[static_cast<std::size_t>(c)] = '+';
      const std::string label = time_label(t, false);
      const auto at = static_cast<std::size_t>(c);
      if (at >= free_from && at + label.size() <= labels.size()) {  // labels never overlap
        labels.replace(at, label.size(), label);
        free_from = at + label.size() + 1;
      }
    }
    while (!labels.empty() && labels.back() == ' ') labels.pop_back();
    out.push_back(std::string(9, ' ') + "+" + axis);
    std::string unit = style.relative_time ? "  (min:s ago)" : "  (t, min:s)";
    out.push_back(std::string(10, ' ') + labels.substr(0, static_cast<std::size_t>(std::max(0, width - 10))));
    if (static_cast<int>(out.back().size() + unit.size()) <= width) out.back() += unit;
  }
  return out;
}

}  // namespace gyrod::tools::gyroctl
