#include "core/readout/scale_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <string>

#include <Eigen/Dense>

#include "core/error.hpp"
#include "core/readout/column_profile.hpp"
#include "core/readout/line_fit.hpp"

namespace gyrod::core::readout {

namespace {

constexpr int kBlockRows = 8;
constexpr double kPeriodicScore = 0.5;  // normalised autocorrelation that counts as a comb

double median(std::vector<double> v) {
  if (v.empty()) {
    return 0.0;
  }
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Sharp-line signal of a profile: p(x) - (p(x - 2) + p(x + 2)) / 2, mean removed.
std::vector<double> sharp_part(const std::vector<double>& p) {
  std::vector<double> h(p.size(), 0.0);
  if (p.size() < 8) {
    return h;
  }
  for (std::size_t x = 2; x + 2 < p.size(); ++x) h[x] = p[x] - 0.5 * (p[x - 2] + p[x + 2]);
  const double mean = std::accumulate(h.begin() + 2, h.end() - 2, 0.0) / static_cast<double>(h.size() - 4);
  for (std::size_t x = 2; x + 2 < p.size(); ++x) h[x] -= mean;
  h[0] = h[1] = h[h.size() - 1] = h[h.size() - 2] = 0.0;
  return h;
}

struct Periodicity {
  double score = 0.0;  // normalised autocorrelation at the comb's lag
  double lag_px = 0.0;
};

// The comb's pitch: the smallest lag whose autocorrelation comes within 80 % of the
// largest one in [min_lag, max_lag] (multiples of the pitch correlate as well).
Periodicity periodicity(const std::vector<double>& h, int min_lag, int max_lag) {
  Periodicity result;
  const auto n = static_cast<int>(h.size());
  double energy = 0.0;
  for (double v : h) energy += v * v;
  if (energy <= 0.0 || max_lag <= min_lag || max_lag >= n / 2) {
    return result;
  }
  std::vector<double> ac(static_cast<std::size_t>(max_lag + 2), 0.0);
  for (int lag = std::max(1, min_lag - 1); lag <= max_lag + 1; ++lag) {
    double s = 0.0;
    for (int x = 0; x + lag < n; ++x) s += h[static_cast<std::size_t>(x)] * h[static_cast<std::size_t>(x + lag)];
    ac[static_cast<std::size_t>(lag)] = s / energy;
  }
  double best = 0.0;
  for (int lag = min_lag; lag <= max_lag; ++lag) best = std::max(best, ac[static_cast<std::size_t>(lag)]);
  for (int lag = min_lag; lag <= max_lag; ++lag) {
    const double a = ac[static_cast<std::size_t>(lag)];
    if (a >= 0.8 * best && a >= ac[static_cast<std::size_t>(lag - 1)] && a >= ac[static_cast<std::size_t>(lag + 1)]) {
      const double left = ac[static_cast<std::size_t>(lag - 1)];
      const double right = ac[static_cast<std::size_t>(lag + 1)];
      const double curvature = left - 2.0 * a + right;
      const double offset = curvature < 0.0 ? std::clamp(0.5 * (left - right) / curvature, -0.5, 0.5) : 0.0;
      result.score = a;
      result.lag_px = lag + offset;
      return result;
    }
  }
  return result;
}

std::vector<double> band_profile(const cv::Mat& frame, PixelRange rows) {
  ColumnProfile profile;
  profile.reserve(frame.cols);
  profile.compute(frame, rows, {0, frame.cols});
  return profile.mean();
}

void require_frame(const cv::Mat& frame) {
  if (frame.empty() || frame.type() != CV_8UC1 || frame.dims != 2) {
    throw InputError("scale calibration: need a non-empty 8-bit grey frame (CV_8UC1)");
  }
  if (frame.cols < 64 || frame.rows < kBlockRows) {
    throw InputError("scale calibration: frame too small (need at least 64 x 8 pixels)");
  }
}

int max_lag_for(const cv::Mat& frame, double max_pitch_px) {
  const double limit = max_pitch_px > 0.0 ? max_pitch_px : frame.cols / 8.0;
  return std::min(static_cast<int>(std::ceil(limit)), frame.cols / 2 - 2);
}

// Polarity-signed height of a tick above the local ground at column x in row y.
double darkness_at(const cv::Mat& frame, int y, double x, double half_pitch, Polarity polarity) {
  const int w = frame.cols;
  const auto* row = frame.ptr<std::uint8_t>(y);
  const auto left = static_cast<int>(std::lround(x - half_pitch));
  const auto right = static_cast<int>(std::lround(x + half_pitch));
  if (left < 0 || right >= w) {
    return 0.0;
  }
  const double ground = 0.5 * (row[left] + row[right]);
  const auto x0 = static_cast<int>(std::floor(x));
  const double a = row[std::clamp(x0, 0, w - 1)];
  const double b = row[std::clamp(x0 + 1, 0, w - 1)];
  return polarity == Polarity::dark ? ground - std::min(a, b) : std::max(a, b) - ground;
}

struct LineFitOfScale {
  double zero = 0.0;   // a in x = a + p k
  double pitch = 0.0;  // p
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  double rms = 0.0;
};

// Least squares x = a + p k over the used ticks.
LineFitOfScale fit_scale(const std::vector<TickMark>& ticks) {
  Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
  int n = 0;
  for (const TickMark& t : ticks) {
    if (!t.used) continue;
    const Eigen::Vector2d row(1.0, t.index);
    normal += row * row.transpose();
    rhs += row * t.x_px;
    ++n;
  }
  LineFitOfScale f;
  if (n < 3 || std::abs(normal.determinant()) < 1e-9) {
    return f;
  }
  const Eigen::Vector2d x = normal.ldlt().solve(rhs);
  f.zero = x[0];
  f.pitch = x[1];
  double rss = 0.0;
  for (const TickMark& t : ticks) {
    if (!t.used) continue;
    const double r = t.x_px - (f.zero + f.pitch * t.index);
    rss += r * r;
  }
  f.rms = std::sqrt(rss / n);
  f.covariance = normal.inverse() * (rss / std::max(1, n - 2));
  return f;
}

// Local maxima of the polarity-signed high-passed band profile, each fitted with the line
// model; `typical` receives a typical tick's height (for the label reading).
std::vector<TickMark> find_tick_marks(const std::vector<double>& profile, double pitch_px, Polarity polarity,
                                      double& typical) {
  const auto w = static_cast<int>(profile.size());
  const int d = std::max(2, static_cast<int>(std::lround(0.5 * pitch_px)));
  const double sign = polarity == Polarity::dark ? -1.0 : 1.0;
  std::vector<double> line(static_cast<std::size_t>(w), 0.0);
  for (int x = d; x < w - d; ++x) {
    const auto i = static_cast<std::size_t>(x);
    line[i] = sign * (profile[i] -
                      0.5 * (profile[i - static_cast<std::size_t>(d)] + profile[i + static_cast<std::size_t>(d)]));
  }
  std::vector<int> peaks;
  std::vector<double> heights;
  for (int x = d + 1; x < w - d - 1; ++x) {
    const auto i = static_cast<std::size_t>(x);
    if (line[i] > 0.0 && line[i] >= line[i - 1] && line[i] > line[i + 1]) {
      peaks.push_back(x);
      heights.push_back(line[i]);
    }
  }
  const auto expected = static_cast<std::size_t>(std::max(3.0, w / pitch_px));
  std::vector<double> sorted = heights;
  std::sort(sorted.rbegin(), sorted.rend());
  typical = sorted.empty() ? 0.0 : sorted[std::min(sorted.size() - 1, expected / 2)];
  const int half = std::max(4, static_cast<int>(std::floor(0.5 * pitch_px)) - 1);
  std::vector<std::uint8_t> use(static_cast<std::size_t>(2 * half + 1), 1);
  std::vector<TickMark> ticks;
  for (std::size_t j = 0; j < peaks.size(); ++j) {
    if (heights[j] < 0.3 * typical) continue;
    const int x = peaks[j];
    if (x - half < 0 || x + half >= w) continue;
    LineFitRequest rq;
    rq.profile = std::span<const double>(profile.data() + (x - half), use.size());
    rq.use = use;
    rq.first_column = x - half;
    rq.polarity = polarity;
    rq.centre_guess_px = x;
    rq.sigma_guess_px = 0.6;
    const LineFitResult fit = fit_line_profile(rq);
    if (!fit.converged || std::abs(fit.params.centre_px - x) > 1.5) continue;
    TickMark t;
    t.x_px = fit.params.centre_px;
    t.sd_px = fit.centre_sd_px;
    t.width_px = fit.params.sigma_px;
    ticks.push_back(t);
  }
  return ticks;
}

double median_width_px(const std::vector<TickMark>& ticks) {
  std::vector<double> widths;
  for (const TickMark& t : ticks) widths.push_back(t.width_px);
  return median(widths);
}

// Lines much wider than the median (the pointer crossing the tick rows) or much narrower
// are not ticks.
bool is_tick_width(const TickMark& t, double median_sigma_px) {
  return t.width_px <= 2.0 * median_sigma_px + 0.2 && t.width_px >= 0.4 * median_sigma_px;
}

// Median distance between neighbouring tick-wide lines, 0 with fewer than four.
double median_spacing_px(const std::vector<TickMark>& ticks) {
  const double sigma = median_width_px(ticks);
  std::vector<double> spacings;
  const TickMark* previous = nullptr;
  for (const TickMark& t : ticks) {
    if (!is_tick_width(t, sigma)) continue;
    if (previous != nullptr) spacings.push_back(t.x_px - previous->x_px);
    previous = &t;
  }
  return spacings.size() >= 4 ? median(spacings) : 0.0;
}

// Numbers the used ticks (left to right) from `reference` outwards, one local spacing at
// a time: under an eyepiece's distortion the pitch changes across the image, and dividing
// by one pitch would put two ticks near the rim on one increment. A line much closer to
// its neighbour than the pitch is not a tick of the comb (dust).
void index_by_walk(std::vector<TickMark>& ticks, std::size_t reference, double pitch_px) {
  ticks[reference].index = 0;
  const auto n = static_cast<std::ptrdiff_t>(ticks.size());
  for (const std::ptrdiff_t step : {std::ptrdiff_t{1}, std::ptrdiff_t{-1}}) {
    double local_pitch = pitch_px;
    auto last = static_cast<std::ptrdiff_t>(reference);
    for (std::ptrdiff_t j = last + step; j >= 0 && j < n; j += step) {
      TickMark& t = ticks[static_cast<std::size_t>(j)];
      if (!t.used) continue;
      const TickMark& previous = ticks[static_cast<std::size_t>(last)];
      const double dx = std::abs(t.x_px - previous.x_px);
      if (dx < 0.6 * local_pitch) {
        t.used = false;
        continue;
      }
      const int labels = std::max(1, static_cast<int>(std::lround(dx / local_pitch)));
      t.index = previous.index + static_cast<int>(step) * labels;
      local_pitch = 0.7 * local_pitch + 0.3 * dx / labels;
      last = j;
    }
  }
}

// Sharp lines in one row: local extrema of the sharp part, of the ticks' sign, at least
// `level` deep.
int lines_in_row(const cv::Mat& frame, int y, double sign, double level) {
  const auto h = sharp_part(band_profile(frame, {y, y + 1}));
  int lines = 0;
  for (std::size_t x = 1; x + 1 < h.size(); ++x) {
    const double v = sign * h[x];
    if (v >= level && v >= sign * h[x - 1] && v > sign * h[x + 1]) ++lines;
  }
  return lines;
}

// Drops rows at the top and bottom of [top, bottom) that lack ticks the middle rows show.
// Under distortion the display's lines bend: the comb's edge rows hold the ticks only
// near the image's middle or sides, and a tick missing rows at one end of the band has
// its band centre moved by its tilt times their offset (seen: 0.006 px in the pointer
// rows, 2-3x the map's sigma). A couple of lines may be missing anywhere (the pointer
// crossing the rows, a tick fading at the eyepiece's rim).
void trim_partial_rows(const cv::Mat& frame, int& top, int& bottom) {
  constexpr int kMissingAllowed = 2;
  if (bottom - top < 8) return;
  const int middle = (top + bottom) / 2;
  const auto h = sharp_part(band_profile(frame, {middle, middle + 1}));
  double dark = 0.0;
  double bright = 0.0;
  for (double v : h) {
    dark = std::max(dark, -v);
    bright = std::max(bright, v);
  }
  const double sign = dark >= bright ? -1.0 : 1.0;
  std::vector<double> peaks;
  for (std::size_t x = 1; x + 1 < h.size(); ++x) {
    const double v = sign * h[x];
    if (v > 0.0 && v >= sign * h[x - 1] && v > sign * h[x + 1]) peaks.push_back(v);
  }
  std::sort(peaks.rbegin(), peaks.rend());
  if (peaks.size() < 8) return;
  // Half the depth of a typical tick: the strongest eighth of the peaks are surely ticks.
  const double level = 0.5 * peaks[peaks.size() / 16];
  int most = 0;
  for (int y = top; y < bottom; ++y) most = std::max(most, lines_in_row(frame, y, sign, level));
  const int needed = most - kMissingAllowed;
  const int original_top = top;
  const int original_bottom = bottom;
  while (top < bottom && lines_in_row(frame, top, sign, level) < needed) ++top;
  while (bottom > top && lines_in_row(frame, bottom - 1, sign, level) < needed) --bottom;
  if (bottom - top < 4) {  // no core of full rows: keep what the comb said
    top = original_top;
    bottom = original_bottom;
  }
}

}  // namespace

std::string_view name(ZeroSource source) {
  switch (source) {
    case ZeroSource::hint:
      return "hint";
    case ZeroSource::labels:
      return "labels";
    case ZeroSource::image_centre:
      return "image_centre";
  }
  return "unknown";
}

PixelRange find_tick_rows(const cv::Mat& frame, double min_pitch_px, double max_pitch_px, double* pitch_px) {
  require_frame(frame);
  const int min_lag = std::max(2, static_cast<int>(std::floor(min_pitch_px)));
  const int max_lag = max_lag_for(frame, max_pitch_px);
  const int blocks = frame.rows / kBlockRows;
  std::vector<Periodicity> block(static_cast<std::size_t>(blocks));
  for (int b = 0; b < blocks; ++b) {
    const auto h = sharp_part(band_profile(frame, {b * kBlockRows, (b + 1) * kBlockRows}));
    block[static_cast<std::size_t>(b)] = periodicity(h, min_lag, max_lag);
  }
  // Largest run of periodic blocks.
  int best_begin = -1;
  int best_size = 0;
  for (int b = 0; b < blocks;) {
    if (block[static_cast<std::size_t>(b)].score < kPeriodicScore) {
      ++b;
      continue;
    }
    int e = b;
    while (e < blocks && block[static_cast<std::size_t>(e)].score >= kPeriodicScore) ++e;
    if (e - b > best_size) {
      best_size = e - b;
      best_begin = b;
    }
    b = e;
  }
  if (best_begin < 0) {
    return {};
  }
  std::vector<double> lags;
  for (int b = best_begin; b < best_begin + best_size; ++b) lags.push_back(block[static_cast<std::size_t>(b)].lag_px);
  const double pitch = median(lags);
  if (pitch_px != nullptr) {
    *pitch_px = pitch;
  }
  // Refine to rows: a row belongs if its own comb is at least half as periodic as the
  // blocks', at the comb's lag; grow from the blocks' run into its neighbours.
  const auto lag = static_cast<int>(std::lround(pitch));
  auto row_score = [&](int y) {
    const auto h = sharp_part(band_profile(frame, {y, y + 1}));
    double energy = 0.0;
    double s0 = 0.0;
    double s1 = 0.0;
    for (std::size_t x = 0; x < h.size(); ++x) {
      energy += h[x] * h[x];
      if (x + static_cast<std::size_t>(lag) < h.size()) s0 += h[x] * h[x + static_cast<std::size_t>(lag)];
      if (x + static_cast<std::size_t>(lag) + 1 < h.size()) s1 += h[x] * h[x + static_cast<std::size_t>(lag) + 1];
    }
    return energy > 0.0 ? std::max(s0, s1) / energy : 0.0;
  };
  const double limit = 0.5 * kPeriodicScore;
  int top = best_begin * kBlockRows;
  int bottom = (best_begin + best_size) * kBlockRows;
  while (top > 0 && row_score(top - 1) >= limit) --top;
  while (top < bottom - 1 && row_score(top) < limit) ++top;
  while (bottom < frame.rows && row_score(bottom) >= limit) ++bottom;
  while (bottom > top + 1 && row_score(bottom - 1) < limit) --bottom;
  trim_partial_rows(frame, top, bottom);
  return {top, bottom};
}

ScaleCalibration calibrate_scale(const cv::Mat& frame, const ScaleCalibrationOptions& options) {
  require_frame(frame);
  if (options.sign != 1 && options.sign != -1) {
    throw InputError("scale calibration: sign must be 1 or -1");
  }
  ScaleCalibration cal;
  double pitch0 = 0.0;
  const int min_lag = std::max(2, static_cast<int>(std::floor(options.min_pitch_px)));
  const int max_lag = max_lag_for(frame, options.max_pitch_px);
  if (options.tick_rows.empty()) {
    cal.tick_rows = find_tick_rows(frame, options.min_pitch_px, options.max_pitch_px, &pitch0);
    if (cal.tick_rows.empty()) {
      throw InputError(
          "scale calibration: no rows with a regular comb of tick marks found; give the tick rows "
          "(scale.tick_rows = [y0, y1]) and check focus and lighting");
    }
  } else {
    if (options.tick_rows.begin < 0 || options.tick_rows.end > frame.rows || options.tick_rows.empty()) {
      throw InputError("scale calibration: tick rows [y0, y1) must be a non-empty range inside the frame");
    }
    cal.tick_rows = options.tick_rows;
    pitch0 = periodicity(sharp_part(band_profile(frame, cal.tick_rows)), min_lag, max_lag).lag_px;
  }
  if (!(pitch0 >= options.min_pitch_px)) {
    throw InputError("scale calibration: the tick rows show no regular comb of tick marks");
  }

  // Candidate ticks, then the pitch from their spacing: the autocorrelation's lag is
  // only a start, since with sub-pixel-sharp ticks under distortion a multiple of the
  // pitch can correlate better than the pitch itself (seen: 29.4 px for a 15.6 px comb).
  const std::vector<double> profile = band_profile(frame, cal.tick_rows);
  const int w = frame.cols;
  double typical = 0.0;
  cal.ticks = find_tick_marks(profile, pitch0, options.polarity, typical);
  const double spacing = median_spacing_px(cal.ticks);
  if (spacing >= options.min_pitch_px && std::abs(spacing / pitch0 - 1.0) > 0.2) {
    pitch0 = spacing;
    cal.ticks = find_tick_marks(profile, pitch0, options.polarity, typical);
  }
  cal.ticks_found = static_cast<int>(cal.ticks.size());
  if (cal.ticks.size() < 5) {
    throw InputError("scale calibration: fewer than 5 tick marks found in rows [" +
                     std::to_string(cal.tick_rows.begin) + ", " + std::to_string(cal.tick_rows.end) +
                     "): check the rows, focus and polarity");
  }

  // Wide lines (the pointer crossing the tick rows) and odd widths are not ticks.
  cal.tick_sigma_px = median_width_px(cal.ticks);
  int not_ticks = 0;
  for (TickMark& t : cal.ticks) {
    t.used = is_tick_width(t, cal.tick_sigma_px);
    not_ticks += t.used ? 0 : 1;
  }

  // Robust fit of x = a + p k: indices by walking from the tick nearest the centre,
  // refit, drop outliers (the indices stay: a tick dropped is not renumbered).
  std::size_t reference = cal.ticks.size();
  for (std::size_t j = 0; j < cal.ticks.size(); ++j) {
    if (cal.ticks[j].used && (reference == cal.ticks.size() ||
                              std::abs(cal.ticks[j].x_px - 0.5 * w) < std::abs(cal.ticks[reference].x_px - 0.5 * w))) {
      reference = j;
    }
  }
  if (reference == cal.ticks.size()) {
    throw InputError("scale calibration: no line in the tick rows has a tick's width");
  }
  index_by_walk(cal.ticks, reference, pitch0);
  std::vector<std::uint8_t> numbered(cal.ticks.size());
  for (std::size_t j = 0; j < cal.ticks.size(); ++j) numbered[j] = cal.ticks[j].used ? 1 : 0;
  LineFitOfScale fit;
  for (int iteration = 0; iteration < 6; ++iteration) {
    fit = fit_scale(cal.ticks);
    if (fit.pitch <= 0.0) break;
    std::vector<double> deviations;
    for (const TickMark& t : cal.ticks) {
      if (t.used) deviations.push_back(std::abs(t.x_px - (fit.zero + fit.pitch * t.index)));
    }
    const double limit = std::max(0.05, 4.0 * 1.4826 * median(deviations));
    bool changed = false;
    for (std::size_t j = 0; j < cal.ticks.size(); ++j) {
      TickMark& t = cal.ticks[j];
      const bool keep = numbered[j] != 0 && std::abs(t.x_px - (fit.zero + fit.pitch * t.index)) <= limit;
      changed = changed || keep != t.used;
      t.used = keep;
    }
    if (!changed && iteration > 0) break;
  }
  if (fit.pitch <= 0.0) {
    throw InputError("scale calibration: the tick marks do not fit a linear scale");
  }
  // Two ticks on one increment: the pitch found is not the comb's (a proposal from it
  // would label every reading wrong, with small residuals nowhere to warn).
  for (std::size_t a = 0; a < cal.ticks.size(); ++a) {
    for (std::size_t b = a + 1; b < cal.ticks.size(); ++b) {
      if (cal.ticks[a].used && cal.ticks[b].used && cal.ticks[a].index == cal.ticks[b].index) {
        char text[256];
        std::snprintf(text, sizeof text,
                      "scale calibration: the ticks at %.1f px and %.1f px fall on one increment of the %.2f px "
                      "pitch found, so that pitch is not the comb's; check the tick rows (scale.tick_rows) and focus",
                      cal.ticks[a].x_px, cal.ticks[b].x_px, fit.pitch);
        throw InputError(text);
      }
    }
  }

  // Long ticks: the top row of each tick's vertical line; every 5th reaches higher.
  const double half_pitch = 0.5 * fit.pitch;
  for (TickMark& t : cal.ticks) {
    if (!t.used) continue;
    const double reference_darkness =
        darkness_at(frame, (cal.tick_rows.begin + cal.tick_rows.end) / 2, t.x_px, half_pitch, options.polarity);
    int top = cal.tick_rows.end - 1;
    int misses = 0;
    for (int y = cal.tick_rows.end - 1; y >= 0 && misses < 2; --y) {
      if (darkness_at(frame, y, t.x_px, half_pitch, options.polarity) >= 0.5 * reference_darkness) {
        top = y;
        misses = 0;
      } else {
        ++misses;
      }
    }
    t.top_row = top;
  }
  auto residue = [](int k) { return ((k % 5) + 5) % 5; };
  std::array<std::vector<double>, 5> tops;
  for (const TickMark& t : cal.ticks) {
    if (t.used) tops[static_cast<std::size_t>(residue(t.index))].push_back(t.top_row);
  }
  int long_class = -1;
  {
    std::array<double, 5> m{};
    for (std::size_t r = 0; r < 5; ++r) m[r] = tops[r].size() >= 2 ? median(tops[r]) : 1e9;
    const auto best = static_cast<std::size_t>(std::min_element(m.begin(), m.end()) - m.begin());
    double second = 1e9;
    for (std::size_t r = 0; r < 5; ++r) {
      if (r != best) second = std::min(second, m[r]);
    }
    if (m[best] < 1e9 && second < 1e9 && m[best] <= second - 3.0) {
      long_class = static_cast<int>(best);
    }
  }
  cal.long_ticks_found = long_class >= 0;
  auto is_long = [&](const TickMark& t) { return long_class >= 0 && residue(t.index) == long_class; };

  // Zero: the hint, else the labels, else the image centre.
  int zero_index = 0;
  bool zero_found = false;
  auto nearest_tick_index = [&](double x, bool long_only) {
    double best = 1e18;
    int index = 0;
    for (const TickMark& t : cal.ticks) {
      if (!t.used || (long_only && !is_long(t))) continue;
      const double model = fit.zero + fit.pitch * t.index;
      if (std::abs(model - x) < best) {
        best = std::abs(model - x);
        index = t.index;
      }
    }
    return index;
  };
  if (options.zero_hint_px) {
    zero_index = nearest_tick_index(*options.zero_hint_px, cal.long_ticks_found);
    zero_found = true;
    cal.zero_source = ZeroSource::hint;
  } else if (cal.long_ticks_found) {
    // Label widths above the long ticks: one digit for |k| = 0 and 5, two or more beyond.
    struct Label {
      int index;
      double width;
    };
    std::vector<Label> labels;
    // Every long tick the fitted scale puts inside the frame, seen or covered (by the
    // pointer, say), below the long ticks' median top row.
    const int long_top = static_cast<int>(std::lround(median(tops[static_cast<std::size_t>(long_class)])));
    const int k_first = static_cast<int>(std::ceil((2.0 * fit.pitch - fit.zero) / fit.pitch));
    const int k_last = static_cast<int>(std::floor((w - 1 - 2.0 * fit.pitch - fit.zero) / fit.pitch));
    for (int k = k_first; k <= k_last; ++k) {
      if (residue(k) != long_class) continue;
      const double x = fit.zero + fit.pitch * k;
      const int y1 = long_top - 1;
      const int y0 = std::max(0, y1 - static_cast<int>(std::lround(3.0 * fit.pitch)));
      const auto x0 = static_cast<int>(std::lround(x - 2.0 * fit.pitch));
      const auto x1 = static_cast<int>(std::lround(x + 2.0 * fit.pitch));
      if (y1 - y0 < 4 || x0 < 0 || x1 >= w) continue;
      const cv::Mat zone = frame(cv::Range(y0, y1), cv::Range(x0, x1 + 1));
      std::vector<double> values(zone.begin<std::uint8_t>(), zone.end<std::uint8_t>());
      const double ground = median(values);
      const double contrast = std::max(8.0, 0.5 * typical);  // ink: half a tick's depth
      int first = -1;
      int last = -1;
      for (int c = 0; c < zone.cols; ++c) {
        int ink = 0;
        for (int r = 0; r < zone.rows; ++r) {
          const double v = zone.at<std::uint8_t>(r, c);
          ink += (options.polarity == Polarity::dark ? ground - v : v - ground) > contrast ? 1 : 0;
        }
        if (ink >= 2) {
          if (first < 0) first = c;
          last = c;
        }
      }
      labels.push_back({k, first < 0 ? 0.0 : last - first + 1.0});
    }
    double narrowest = 1e9;
    for (const Label& l : labels) {
      if (l.width > 0.0) narrowest = std::min(narrowest, l.width);
    }
    auto width_of = [&](int k) {
      for (const Label& l : labels) {
        if (l.index == k) return l.width;
      }
      return -1.0;  // outside the frame
    };
    auto narrow = [&](double width) { return width > 0.0 && width <= 1.5 * narrowest; };
    auto wide = [&](double width) { return width > 1.5 * narrowest; };
    // Zero: a one-digit label whose neighbours at +-5 (where visible) have one digit
    // too and those at +-10 (where visible) more; at least one of each seen.
    int runs = 0;
    for (const Label& l : labels) {
      if (!narrow(l.width)) continue;
      const double a = width_of(l.index - 5);
      const double b = width_of(l.index + 5);
      const double c = width_of(l.index - 10);
      const double e = width_of(l.index + 10);
      const bool near_ok = (a < 0.0 || narrow(a)) && (b < 0.0 || narrow(b)) && (narrow(a) || narrow(b));
      const bool far_ok = (c < 0.0 || wide(c)) && (e < 0.0 || wide(e)) && (wide(c) || wide(e));
      if (near_ok && far_ok) {
        zero_index = l.index;
        ++runs;
      }
    }
    if (runs == 1) {
      zero_found = true;
      cal.zero_source = ZeroSource::labels;
    }
  }
  if (!zero_found) {
    zero_index = nearest_tick_index(0.5 * w, cal.long_ticks_found);
    cal.zero_source = ZeroSource::image_centre;
    cal.notes.emplace_back(
        "scale zero not identified (no hint, labels not read): took the " +
        std::string(cal.long_ticks_found ? "long " : "") +
        "tick nearest the image centre; pass the approximate zero column as a hint if that is wrong");
  }

  // Re-index from the zero and report.
  for (TickMark& t : cal.ticks) t.index -= zero_index;
  fit = fit_scale(cal.ticks);
  cal.scale.zero_px = fit.zero;
  cal.scale.px_per_incr = fit.pitch;
  cal.scale.sign = options.sign;
  cal.zero_sd_px = std::sqrt(std::max(0.0, fit.covariance(0, 0)));
  cal.pitch_sd_px = std::sqrt(std::max(0.0, fit.covariance(1, 1)));
  cal.residual_rms_px = fit.rms;
  for (TickMark& t : cal.ticks) {
    t.residual_px = t.x_px - (fit.zero + fit.pitch * t.index);
    if (t.used) {
      ++cal.ticks_used;
      cal.residual_max_px = std::max(cal.residual_max_px, std::abs(t.residual_px));
    }
  }
  // Pixel integration widens a tick by half a pixel; a little margin for camera shifts.
  cal.suggested_mask_half_width_px = 3.0 * cal.tick_sigma_px + 0.8;
  cal.notes.emplace_back("scale.sign = " + std::to_string(options.sign) +
                         " was given, not measured: the ticks and |k| labels look the same both ways; check "
                         "that increments grow to the " +
                         (options.sign > 0 ? "right" : "left") + " on the display");
  if (!cal.long_ticks_found) {
    cal.notes.emplace_back("every 5th (long) tick not told apart: zero snaps to the nearest tick");
  }
  if (not_ticks > 0) {
    cal.notes.emplace_back(std::to_string(not_ticks) +
                           " line(s) of another width left out (the pointer crossing the tick rows?)");
  }
  return cal;
}

}  // namespace gyrod::core::readout
