// DisplayRenderer for warped scenes (camera roll or lens distortion): every pixel's
// display point is computed once (SceneGeometry::display_point at zero shift; a camera
// shift s then moves it by (-s cos roll, +s sin roll)), the scale layer (ticks, digits,
// the pointer rows' weights) per camera shift, and the pointer per frame in its own
// columns only. Lines are drawn from tables of their profile averaged over a pixel's
// footprint on the display (its width in display px, from the map's derivative), so the
// position of every line is exact and its shape exact to the table's resolution. The
// pointer's motion during the exposure widens the footprint (a box of the smear's
// length, combined with the pixel's as a box of the summed variance: exact in position,
// a fourth-order approximation of the shape for smears well below a pixel).
#include <algorithm>
#include <cmath>

#include "core/gaussian_line.hpp"
#include "sim/display_renderer.hpp"

namespace gyrod::sim {

namespace {

using core::normal_cdf;

constexpr double kFootprintStep = 0.01;  // display px per image px between table rows
constexpr double kTableStepPx = 1.0 / 128.0;
constexpr double kMaxSmearPx = 1.0;  // longer smears are drawn as this long (the simulator's are < 0.2 px)

// Weight of a row range [top, bottom) for a pixel whose centre sees display row `y` and
// which covers `extent` display rows, softened by defocus.
float range_weight(double y, int top, int bottom, double blur_px, double extent) {
  if (blur_px > 0.0) {
    return static_cast<float>(normal_cdf((y - top) / blur_px) - normal_cdf((y - bottom) / blur_px));
  }
  const double overlap =
      std::min(y + 0.5 * extent, static_cast<double>(bottom)) - std::max(y - 0.5 * extent, static_cast<double>(top));
  return overlap <= 0.0 ? 0.0F : static_cast<float>(std::min(1.0, overlap / extent));
}

// Bilinear sample of a CV_32F raster whose pixel (c, r) has its centre at display (c, r + 0.5).
float sample_bilinear(const cv::Mat& raster, double x, double y) {
  const double row = y - 0.5;
  const int c0 = static_cast<int>(std::floor(x));
  const int r0 = static_cast<int>(std::floor(row));
  const double fx = x - c0;
  const double fy = row - r0;
  auto at = [&](int r, int c) -> double {
    return (r < 0 || c < 0 || r >= raster.rows || c >= raster.cols) ? 0.0 : raster.at<float>(r, c);
  };
  return static_cast<float>((1.0 - fy) * ((1.0 - fx) * at(r0, c0) + fx * at(r0, c0 + 1)) +
                            fy * ((1.0 - fx) * at(r0 + 1, c0) + fx * at(r0 + 1, c0 + 1)));
}

}  // namespace

int DisplayRenderer::FootprintTable::footprint_index(double footprint) const {
  const long index = std::lround((footprint - footprint_min) / footprint_step);
  return static_cast<int>(std::clamp(index, 0L, static_cast<long>(footprints - 1)));
}

float DisplayRenderer::FootprintTable::at(int footprint, double offset_px) const {
  const double u = (offset_px + reach_px) / step_px;
  if (!(u >= 0.0) || u >= length - 1) {
    return 0.0F;
  }
  const auto i = static_cast<int>(u);
  const auto f = static_cast<float>(u - i);
  const float* row = &values[static_cast<std::size_t>(footprint) * static_cast<std::size_t>(length)];
  return row[i] + f * (row[i + 1] - row[i]);
}

void DisplayRenderer::build_warp() {
  const int w = scene_.width_px;
  const int h = scene_.height_px;
  const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  cos_roll_ = std::cos(scene_.camera_roll_rad);
  sin_roll_ = std::sin(scene_.camera_roll_rad);
  display_dx_.resize(n);
  display_y_.resize(n);
  row_footprint_y_.resize(n);
  std::vector<double> xs(n);
  std::vector<double> ys(n);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const Point2 p = geometry_.display_point({static_cast<double>(x), y + 0.5}, 0.0);
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      xs[i] = p.x;
      ys[i] = p.y;
      display_dx_[i] = static_cast<float>(p.x - x);
      display_y_[i] = static_cast<float>(p.y);
    }
  }
  // A pixel's footprint on the display: display px per image px along x (for the
  // vertical lines) and display rows per image row (for the row ranges).
  footprint_x_.resize(n);
  tick_footprint_.resize(n);
  row_display_y_min_.assign(static_cast<std::size_t>(h), 1e30F);
  row_display_y_max_.assign(static_cast<std::size_t>(h), -1e30F);
  row_has_content_.assign(static_cast<std::size_t>(h), 0);
  double lo = 1e300;
  double hi = -1e300;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const int xl = std::max(0, x - 1);
      const int xr = std::min(w - 1, x + 1);
      const int yu = std::max(0, y - 1);
      const int yd = std::min(h - 1, y + 1);
      footprint_x_[i] = static_cast<float>(std::abs(xs[i - x + xr] - xs[i - x + xl]) / (xr - xl));
      row_footprint_y_[i] = static_cast<float>(
          std::abs(ys[static_cast<std::size_t>(yd) * w + x] - ys[static_cast<std::size_t>(yu) * w + x]) / (yd - yu));
      lo = std::min(lo, static_cast<double>(footprint_x_[i]));
      hi = std::max(hi, static_cast<double>(footprint_x_[i]));
      row_display_y_min_[y] = std::min(row_display_y_min_[y], display_y_[i]);
      row_display_y_max_[y] = std::max(row_display_y_max_[y], display_y_[i]);
    }
  }

  auto make_table = [&](double reach_px, double footprint_lo, double footprint_hi, auto&& mean_over) {
    FootprintTable t;
    t.reach_px = reach_px;
    t.step_px = kTableStepPx;
    t.length = static_cast<int>(std::ceil(2.0 * reach_px / kTableStepPx)) + 2;
    t.footprints = std::min(255, static_cast<int>(std::ceil((footprint_hi - footprint_lo) / kFootprintStep)) + 1);
    t.footprint_min = footprint_lo;
    t.footprint_step = t.footprints > 1 ? (footprint_hi - footprint_lo) / (t.footprints - 1) : kFootprintStep;
    t.values.resize(static_cast<std::size_t>(t.footprints) * static_cast<std::size_t>(t.length));
    for (int j = 0; j < t.footprints; ++j) {
      const double half = 0.5 * (footprint_lo + j * t.footprint_step);
      for (int i = 0; i < t.length; ++i) {
        const double offset = -reach_px + i * kTableStepPx;
        t.values[static_cast<std::size_t>(j) * t.length + i] =
            static_cast<float>(mean_over(offset - half, offset + half));
      }
    }
    return t;
  };
  const double tick_sigma = tick_sigma_eff_px_;
  const double tick_peak = tick_peak_scale_;
  tick_table_ = make_table(6.0 * tick_sigma + 1.0, lo, hi, [&](double a, double b) {
    return tick_peak * tick_sigma * core::kSqrt2Pi * (normal_cdf(b / tick_sigma) - normal_cdf(a / tick_sigma)) /
           (b - a);
  });
  // The pointer's footprints include its smear during the exposure (up to kMaxSmearPx).
  pointer_table_ = make_table(pointer_shape_.reach_px(), lo, std::hypot(hi, kMaxSmearPx),
                              [&](double a, double b) { return pointer_shape_.mean_over(a, b); });
  for (std::size_t i = 0; i < n; ++i) {
    tick_footprint_[i] = static_cast<std::uint8_t>(tick_table_.footprint_index(footprint_x_[i]));
  }
  scale_content_.assign(n, 1.0F);
  pointer_weight_.assign(n, 0.0F);
  pointer_row_.assign(static_cast<std::size_t>(w), 0.0F);
  const auto ticks = static_cast<std::size_t>(std::ceil((w + 2.0 * h) / scene_.scale.px_per_incr)) + 16;
  tick_x_.reserve(2 * ticks);
}

void DisplayRenderer::update_warped_layers(double display_shift_px) {
  if (layers_valid_ && std::abs(display_shift_px - layers_shift_px_) < 1e-6) {
    return;
  }
  const int w = scene_.width_px;
  const int h = scene_.height_px;
  const double d = scene_.defocus_sigma_px;
  const double sx = cos_roll_ * display_shift_px;  // display point = zero-shift point - (sx, -sy)
  const double sy = sin_roll_ * display_shift_px;
  const auto& scale = scene_.scale;

  // Ticks that can be seen at this shift, with their graduation errors.
  double x_min = 1e300;
  double x_max = -1e300;
  for (int y = 0; y < h; y += std::max(1, h - 1)) {
    for (int x = 0; x < w; x += std::max(1, w - 1)) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      x_min = std::min(x_min, x + display_dx_[i] - sx);
      x_max = std::max(x_max, x + display_dx_[i] - sx);
    }
  }
  const double k_a = (x_min - scale.zero_px) / (scale.sign * scale.px_per_incr);
  const double k_b = (x_max - scale.zero_px) / (scale.sign * scale.px_per_incr);
  k_first_ = static_cast<int>(std::floor(std::min(k_a, k_b))) - 3;
  const int k_last = static_cast<int>(std::ceil(std::max(k_a, k_b))) + 3;
  tick_x_.clear();
  for (int k = k_first_; k <= k_last; ++k) {
    tick_x_.push_back(geometry_.tick_display_x_px(k));
  }

  const float tick_depth = static_cast<float>(scene_.tick_depth);
  const double margin = 4.0 * d + 2.0;
  const bool digits = digit_rows_end_ > digit_rows_begin_;
  const double tick_reach = tick_table_.reach_px;
  pointer_rows_begin_ = h;
  pointer_rows_end_ = 0;
  auto overlaps = [&](int y, double top, double bottom) {
    return row_display_y_max_[y] + sy > top - margin && row_display_y_min_[y] + sy < bottom + margin;
  };
  for (int y = 0; y < h; ++y) {
    float* content = &scale_content_[static_cast<std::size_t>(y) * w];
    float* pointer_weight = &pointer_weight_[static_cast<std::size_t>(y) * w];
    const std::size_t row = static_cast<std::size_t>(y) * w;
    const bool active = overlaps(y, scene_.long_tick_top_px, scene_.tick_bottom_px) ||
                        (digits && overlaps(y, scene_.digit_top_px, scene_.digit_top_px + scene_.digit_height_px)) ||
                        overlaps(y, scene_.pointer_top_px, scene_.pointer_bottom_px);
    if (!active) {
      if (row_has_content_[y] != 0) {  // the bands moved off this row (roll and shift)
        std::fill(content, content + w, 1.0F);
        std::fill(pointer_weight, pointer_weight + w, 0.0F);
        row_has_content_[y] = 0;
      }
      continue;
    }
    row_has_content_[y] = 1;
    bool pointer_row = false;
    for (int x = 0; x < w; ++x) {
      const std::size_t i = row + x;
      const double xs = x + display_dx_[i] - sx;
      const double ys = display_y_[i] + sy;
      const double extent = row_footprint_y_[i];
      float value = 1.0F;
      if (ys > scene_.long_tick_top_px - margin && ys < scene_.tick_bottom_px + margin) {
        const float w_all = range_weight(ys, scene_.short_tick_top_px, scene_.tick_bottom_px, d, extent);
        const float w_any = range_weight(ys, scene_.long_tick_top_px, scene_.tick_bottom_px, d, extent);
        const float w_long = std::max(0.0F, w_any - w_all);
        if (w_all > 0.0F || w_long > 0.0F) {
          const long nearest = std::lround((xs - scale.zero_px) / (scale.sign * scale.px_per_incr));
          float all = 0.0F;
          float longs = 0.0F;
          for (long k = nearest - 1; k <= nearest + 1; ++k) {
            const long index = k - k_first_;
            if (index < 0 || index >= static_cast<long>(tick_x_.size())) continue;
            const double offset = xs - tick_x_[static_cast<std::size_t>(index)];
            if (std::abs(offset) >= tick_reach) continue;
            const float v = tick_table_.at(tick_footprint_[i], offset);
            all = std::min(1.0F, all + v);
            if (k % 5 == 0) longs = std::min(1.0F, longs + v);
          }
          value = 1.0F - tick_depth * (w_all * all + w_long * longs);
        }
      }
      if (digits && ys > scene_.digit_top_px - margin && ys < scene_.digit_top_px + scene_.digit_height_px + margin) {
        value *= 1.0F - tick_depth * sample_bilinear(digits_base_, xs, ys);
      }
      content[x] = value;
      float weight = 0.0F;
      if (ys > scene_.pointer_top_px - margin && ys < scene_.pointer_bottom_px + margin) {
        weight = range_weight(ys, scene_.pointer_top_px, scene_.pointer_bottom_px, d, extent);
      }
      pointer_weight[x] = weight;
      pointer_row = pointer_row || weight > 0.0F;
    }
    if (pointer_row) {
      pointer_rows_begin_ = std::min(pointer_rows_begin_, y);
      pointer_rows_end_ = y + 1;
    }
  }
  layers_shift_px_ = display_shift_px;
  layers_valid_ = true;
}

void DisplayRenderer::prepare_warped_pointer(const FrameExposure& exposure) {
  const int n = std::clamp(exposure.sample_count, 1, FrameExposure::kMaxSamples);
  double sum = 0.0;
  double lo = 1e300;
  double hi = -1e300;
  for (int i = 0; i < n; ++i) {
    const double c = exposure.pointer_x_px[i] - exposure.display_shift_px;
    sum += c;
    lo = std::min(lo, c);
    hi = std::max(hi, c);
  }
  pointer_display_x_ = sum / n;
  double variance = 0.0;
  for (int i = 0; i < n; ++i) {
    const double c = exposure.pointer_x_px[i] - exposure.display_shift_px - pointer_display_x_;
    variance += c * c;
  }
  variance /= n;
  // n samples at the middles of n equal parts of a uniform motion of length L have the
  // variance L^2 (n^2 - 1) / (12 n^2).
  pointer_smear_px_ = n > 1 ? std::min(kMaxSmearPx, std::sqrt(12.0 * variance * n * n / (n * n - 1.0))) : 0.0;
  pointer_smear_lo_px_ = lo;
  pointer_smear_hi_px_ = hi;
}

void DisplayRenderer::warped_pointer_row(int y, float* coverage, int& first, int& last) const {
  first = 0;
  last = -1;
  if (y < pointer_rows_begin_ || y >= pointer_rows_end_) {
    return;
  }
  const int w = scene_.width_px;
  const std::size_t row = static_cast<std::size_t>(y) * w;
  const double sx = cos_roll_ * layers_shift_px_;
  const double lo = pointer_smear_lo_px_ - pointer_table_.reach_px;
  const double hi = pointer_smear_hi_px_ + pointer_table_.reach_px;
  // The display column grows along an image row (the map is monotone): bisect for the
  // pointer's columns.
  auto display_x = [&](int x) { return x + display_dx_[row + x] - sx; };
  int a = 0;
  int b = w;
  while (a < b) {
    const int m = (a + b) / 2;
    if (display_x(m) < lo) {
      a = m + 1;
    } else {
      b = m;
    }
  }
  first = a;
  b = w;
  while (a < b) {
    const int m = (a + b) / 2;
    if (display_x(m) <= hi) {
      a = m + 1;
    } else {
      b = m;
    }
  }
  last = a - 1;
  const float depth = static_cast<float>(scene_.pointer_depth);
  const double smear2 = pointer_smear_px_ * pointer_smear_px_;
  for (int x = first; x <= last; ++x) {
    const double footprint =
        smear2 > 0.0 ? std::sqrt(footprint_x_[row + x] * footprint_x_[row + x] + smear2) : footprint_x_[row + x];
    const float v = pointer_table_.at(pointer_table_.footprint_index(footprint), display_x(x) - pointer_display_x_);
    coverage[x] = depth * pointer_weight_[row + x] * v;
  }
}

void DisplayRenderer::row_irradiance_warped(int y, float* value) {
  const int w = scene_.width_px;
  const auto black = static_cast<float>(scene_.black_dn);
  const auto span = static_cast<float>(scene_.white_dn - scene_.black_dn);
  const std::size_t row = static_cast<std::size_t>(y) * w;
  const float* tick = &scale_content_[row];
  const float* light = &illumination_[row];
  float* pointer = pointer_row_.data();  // zero outside the pointer's columns
  int first = 0;
  int last = -1;
  warped_pointer_row(y, pointer, first, last);
  const float gain = gain_;
  if (scene_.polarity == Polarity::bright_on_dark) {
    for (int x = 0; x < w; ++x) {
      const float content = 1.0F - tick[x] * (1.0F - pointer[x]);
      value[x] = light[x] * gain * (black + span * content);
    }
  } else {
    for (int x = 0; x < w; ++x) {
      const float content = tick[x] * (1.0F - pointer[x]);
      value[x] = light[x] * gain * (black + span * content);
    }
  }
  for (int x = first; x <= last; ++x) {
    pointer[x] = 0.0F;
  }
}

}  // namespace gyrod::sim
