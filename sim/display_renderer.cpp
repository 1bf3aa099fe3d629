#include "sim/display_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "core/gaussian_line.hpp"
#include "sim/gaussian_table.hpp"
#include "sim/scene_geometry.hpp"

namespace gyrod::sim {

namespace {

using core::normal_cdf;

void require(bool condition, const std::string& message) {
  if (!condition) {
    throw InputError("simulated scene: " + message);
  }
}

void validate(const SceneParams& s) {
  require(s.width_px >= 64 && s.width_px <= 8192, "width_px must be 64..8192");
  require(s.height_px >= 64 && s.height_px <= 8192, "height_px must be 64..8192");
  require(s.scale.px_per_incr > 0.5, "scale.px_per_incr must be > 0.5");
  require(s.scale.sign == 1 || s.scale.sign == -1, "scale.sign must be +1 or -1");
  auto rows_ok = [&](int top, int bottom) { return 0 <= top && top < bottom && bottom <= s.height_px; };
  require(rows_ok(s.pointer_top_px, s.pointer_bottom_px),
          "pointer rows [pointer_top_px, pointer_bottom_px) must be a non-empty range inside the image");
  require(rows_ok(s.long_tick_top_px, s.tick_bottom_px) && s.long_tick_top_px <= s.short_tick_top_px &&
              s.short_tick_top_px < s.tick_bottom_px,
          "tick rows need 0 <= long_tick_top_px <= short_tick_top_px < tick_bottom_px <= height_px");
  require(s.digit_height_px >= 0 && s.digit_top_px >= 0 && s.digit_top_px + s.digit_height_px <= s.height_px,
          "digit rows must lie inside the image");
  require(s.pointer_sigma_px > 0.05 && s.pointer_sigma_px < 50.0, "pointer_sigma_px must be in (0.05, 50)");
  require(s.tick_sigma_px > 0.05 && s.tick_sigma_px < 50.0, "tick_sigma_px must be in (0.05, 50)");
  require(s.pointer_depth >= 0.0 && s.pointer_depth <= 1.0, "pointer_depth must be in [0, 1]");
  require(s.tick_depth >= 0.0 && s.tick_depth <= 1.0, "tick_depth must be in [0, 1]");
  require(s.white_dn >= 0.0 && s.white_dn <= 255.0 && s.black_dn >= 0.0 && s.black_dn < s.white_dn,
          "need 0 <= black_dn < white_dn <= 255");
  require(s.vignetting >= 0.0 && s.vignetting < 0.9, "vignetting must be in [0, 0.9)");
  require(std::abs(s.gradient) < 0.9, "gradient must be in (-0.9, 0.9)");
  require(s.defocus_sigma_px >= 0.0 && s.defocus_sigma_px < 20.0, "defocus_sigma_px must be in [0, 20)");
  require(s.read_noise_dn >= 0.0, "read_noise_dn must be >= 0");
  require(s.electrons_per_dn >= 0.0, "electrons_per_dn must be >= 0 (0 = no shot noise)");
  require(s.flicker_fraction >= 0.0 && s.flicker_fraction < 0.5, "flicker_fraction must be in [0, 0.5)");
  require(s.jpeg_quality >= 0 && s.jpeg_quality <= 100, "jpeg_quality must be 0 (off) or 1..100");
  require(s.graduation.error_incr >= 0.0 && s.graduation.error_incr < 0.5, "graduation.error_incr must be in [0, 0.5)");
  const auto& e = s.eyepiece;
  require(e.radius_px >= 0.0, "eyepiece.radius_px must be >= 0 (0: no eyepiece circle)");
  require(e.radius_px == 0.0 || (e.edge_sigma_px > 0.05 && e.edge_sigma_px < 200.0),
          "eyepiece.edge_sigma_px must be in (0.05, 200)");
  require(e.rim_vignetting >= 0.0 && e.rim_vignetting < 1.0, "eyepiece.rim_vignetting must be in [0, 1)");
  require(std::isfinite(s.camera_thermal_drift_px) && std::abs(s.camera_thermal_drift_px) < 1000.0,
          "camera_thermal_drift_px must be in (-1000, 1000)");
  require(s.camera_thermal_tau_s > 0.0, "camera_thermal_tau_s must be > 0");
}

const SceneParams& validated(const SceneParams& s) {
  validate(s);
  return s;
}

// Weight of a row range [top, bottom) at row `y`, softened by defocus.
float row_weight(int y, int top, int bottom, double blur_px) {
  if (blur_px <= 0.0) {
    return (y >= top && y < bottom) ? 1.0F : 0.0F;
  }
  const double centre = y + 0.5;
  return static_cast<float>(normal_cdf((centre - top) / blur_px) - normal_cdf((centre - bottom) / blur_px));
}

}  // namespace

DisplayRenderer::DisplayRenderer(const SceneParams& scene)
    : scene_(validated(scene)), geometry_(scene_), pointer_shape_(scene_), warped_(geometry_.warped()) {
  const int w = scene_.width_px;
  const int h = scene_.height_px;
  const double d = scene_.defocus_sigma_px;

  pointer_sigma_eff_px_ = std::hypot(scene_.pointer_sigma_px, d);
  pointer_peak_scale_ = scene_.pointer_sigma_px / pointer_sigma_eff_px_;
  tick_sigma_eff_px_ = std::hypot(scene_.tick_sigma_px, d);
  tick_peak_scale_ = scene_.tick_sigma_px / tick_sigma_eff_px_;

  illumination_.resize(static_cast<std::size_t>(w) * h);
  const double cx = 0.5 * w;
  const double cy = 0.5 * h;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double rx = (x + 0.5 - cx) / cx;
      const double ry = (y + 0.5 - cy) / cy;
      const double vignette = 1.0 - scene_.vignetting * 0.5 * (rx * rx + ry * ry);
      const double slope = 1.0 + scene_.gradient * ((x + 0.5) / w - 0.5);
      // The eyepiece circle is part of the camera's optics: fixed in the image. Far
      // outside it the light is flushed to 0 (denormal floats would slow every frame).
      double light = vignette * slope;
      if (scene_.eyepiece.radius_px > 0.0) {
        light *= geometry_.eyepiece_transmission({x * 1.0, y + 0.5});
        light = light < 1e-6 ? 0.0 : light;
      }
      illumination_[static_cast<std::size_t>(y) * w + x] = static_cast<float>(light);
    }
  }

  row_all_ticks_.resize(h);
  row_long_only_.resize(h);
  row_pointer_.resize(h);
  for (int y = 0; y < h; ++y) {
    const float all = row_weight(y, scene_.short_tick_top_px, scene_.tick_bottom_px, d);
    const float any = row_weight(y, scene_.long_tick_top_px, scene_.tick_bottom_px, d);
    row_all_ticks_[y] = all;
    row_long_only_[y] = std::max(0.0F, any - all);
    row_pointer_[y] = row_weight(y, scene_.pointer_top_px, scene_.pointer_bottom_px, d);
  }

  for (int level = 0; level < 256; ++level) {
    double variance = scene_.read_noise_dn * scene_.read_noise_dn;
    if (scene_.electrons_per_dn > 0.0) {
      variance += level / scene_.electrons_per_dn;
    }
    noise_sigma_by_level_[level] = static_cast<float>(std::sqrt(variance));
  }

  // Digits: every 5th increment, centred over its tick, drawn once at zero shift.
  digits_base_ = cv::Mat::zeros(h, w, CV_32F);
  if (scene_.digits && scene_.digit_height_px >= 8) {
    cv::Mat ink = cv::Mat::zeros(h, w, CV_8U);
    const double font_scale = scene_.digit_height_px / 40.0;
    const int k_limit = (static_cast<int>(std::ceil(w / scene_.scale.px_per_incr)) / 5 + 1) * 5;
    for (int k = -k_limit; k <= k_limit; k += 5) {  // multiples of 5 only
      const double x = scene_.scale.zero_px + scene_.scale.sign * scene_.scale.px_per_incr * k;
      const std::string label = std::to_string(std::abs(k));
      int baseline = 0;
      const cv::Size size = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, font_scale, 1, &baseline);
      const cv::Point origin(static_cast<int>(std::lround(x - size.width / 2.0)),
                             scene_.digit_top_px + scene_.digit_height_px - baseline);
      cv::putText(ink, label, origin, cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(255), 1, cv::LINE_AA);
    }
    ink.convertTo(digits_base_, CV_32F, 1.0 / 255.0);
    if (d > 0.0) {
      cv::GaussianBlur(digits_base_, digits_base_, cv::Size(0, 0), d);
    }
    const int margin = static_cast<int>(std::ceil(3.0 * d)) + 2;
    digit_rows_begin_ = std::max(0, scene_.digit_top_px - margin);
    digit_rows_end_ = std::min(h, scene_.digit_top_px + scene_.digit_height_px + margin);
  }

  ticks_all_.assign(w, 0.0F);
  ticks_long_.assign(w, 0.0F);
  pointer_profile_.assign(w, 0.0F);
  noise_row_.assign(w, 0.0F);
  tick_row_.assign(w, 0.0F);
  value_row_.assign(w, 0.0F);
  if (warped_) {
    build_warp();
  }
}

void DisplayRenderer::update_scale_layers(double display_shift_px) {
  if (layers_valid_ && std::abs(display_shift_px - layers_shift_px_) < 1e-6) {
    return;
  }
  const int w = scene_.width_px;
  std::fill(ticks_all_.begin(), ticks_all_.end(), 0.0F);
  std::fill(ticks_long_.begin(), ticks_long_.end(), 0.0F);
  const auto& scale = scene_.scale;
  const int k_limit = static_cast<int>(std::ceil((w + std::abs(display_shift_px)) / scale.px_per_incr)) + 2;
  const double reach = 6.0 * tick_sigma_eff_px_ + 1.0;
  for (int k = -k_limit; k <= k_limit; ++k) {
    const double error_incr = graduation_error_incr(scene_.graduation, k);  // 0 without a graduation error
    const double centre = scale.zero_px + display_shift_px + scale.sign * scale.px_per_incr * (k + error_incr);
    const int first = std::max(0, static_cast<int>(std::floor(centre - reach)));
    const int last = std::min(w - 1, static_cast<int>(std::ceil(centre + reach)));
    for (int x = first; x <= last; ++x) {
      const auto v = static_cast<float>(tick_peak_scale_ * core::pixel_integrated_line(x, centre, tick_sigma_eff_px_));
      ticks_all_[x] = std::min(1.0F, ticks_all_[x] + v);
      if (k % 5 == 0) {
        ticks_long_[x] = std::min(1.0F, ticks_long_[x] + v);
      }
    }
  }
  if (display_shift_px == 0.0) {
    digits_ = digits_base_;
  } else {
    const cv::Matx23d shift(1, 0, display_shift_px, 0, 1, 0);
    cv::warpAffine(digits_base_, digits_, shift, digits_base_.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
  }
  layers_shift_px_ = display_shift_px;
  layers_valid_ = true;
}

void DisplayRenderer::compute_pointer_profile(const FrameExposure& exposure) {
  std::fill(pointer_profile_.begin(), pointer_profile_.end(), 0.0F);
  const int n = std::clamp(exposure.sample_count, 1, FrameExposure::kMaxSamples);
  const int w = scene_.width_px;
  const double reach = 7.0 * pointer_sigma_eff_px_ + 1.0;
  const double weight = pointer_peak_scale_ / n;
  if (scene_.pointer_shape.kind != PointerKind::gaussian) {
    const double shape_reach = pointer_shape_.reach_px();
    for (int i = 0; i < n; ++i) {
      const double centre = exposure.pointer_x_px[i];
      const int first = std::max(0, static_cast<int>(std::floor(centre - shape_reach)));
      const int last = std::min(w - 1, static_cast<int>(std::ceil(centre + shape_reach)));
      for (int x = first; x <= last; ++x) {
        pointer_profile_[x] += static_cast<float>(pointer_shape_.mean_over(x - 0.5 - centre, x + 0.5 - centre) / n);
      }
    }
    return;
  }
  for (int i = 0; i < n; ++i) {
    const double centre = exposure.pointer_x_px[i];
    const int first = std::max(0, static_cast<int>(std::floor(centre - reach)));
    const int last = std::min(w - 1, static_cast<int>(std::ceil(centre + reach)));
    for (int x = first; x <= last; ++x) {
      pointer_profile_[x] += static_cast<float>(weight * core::pixel_integrated_line(x, centre, pointer_sigma_eff_px_));
    }
  }
}

void DisplayRenderer::prepare(const FrameExposure& exposure) {
  gain_ = static_cast<float>(exposure.illumination_gain);
  if (warped_) {
    update_warped_layers(exposure.display_shift_px);
    prepare_warped_pointer(exposure);
    return;
  }
  update_scale_layers(exposure.display_shift_px);
  compute_pointer_profile(exposure);
}

void DisplayRenderer::row_irradiance(int y, float* value) {
  if (warped_) {
    row_irradiance_warped(y, value);
    return;
  }
  const int w = scene_.width_px;
  const auto black = static_cast<float>(scene_.black_dn);
  const auto span = static_cast<float>(scene_.white_dn - scene_.black_dn);
  const auto tick_depth = static_cast<float>(scene_.tick_depth);
  float* tick = tick_row_.data();
  const float* pointer = pointer_profile_.data();
  // Scale content of this row (1 = bare ground): ticks and digits, where there are any.
  const float w_all = row_all_ticks_[y];
  const float w_long = row_long_only_[y];
  if (w_all > 0.0F || w_long > 0.0F) {
    for (int x = 0; x < w; ++x) {
      tick[x] = 1.0F - tick_depth * (w_all * ticks_all_[x] + w_long * ticks_long_[x]);
    }
  } else {
    std::fill(tick, tick + w, 1.0F);
  }
  if (y >= digit_rows_begin_ && y < digit_rows_end_) {
    const auto* digit = digits_.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      tick[x] *= 1.0F - tick_depth * digit[x];
    }
  }
  // The pointer occludes the scale (dark polarity) or lights it (bright polarity).
  const float w_pointer = row_pointer_[y] * static_cast<float>(scene_.pointer_depth);
  const float* light = &illumination_[static_cast<std::size_t>(y) * w];
  const float gain = gain_;
  if (scene_.polarity == Polarity::bright_on_dark) {
    for (int x = 0; x < w; ++x) {
      const float content = 1.0F - tick[x] * (1.0F - w_pointer * pointer[x]);
      value[x] = light[x] * gain * (black + span * content);
    }
  } else {
    for (int x = 0; x < w; ++x) {
      const float content = tick[x] * (1.0F - w_pointer * pointer[x]);
      value[x] = light[x] * gain * (black + span * content);
    }
  }
}

void DisplayRenderer::render_irradiance(const FrameExposure& exposure, cv::Mat& out) {
  out.create(scene_.height_px, scene_.width_px, CV_32FC1);
  prepare(exposure);
  for (int y = 0; y < scene_.height_px; ++y) {
    row_irradiance(y, out.ptr<float>(y));
  }
}

void DisplayRenderer::render(const FrameExposure& exposure, cv::Mat& out) {
  const int w = scene_.width_px;
  const int h = scene_.height_px;
  out.create(h, w, CV_8UC1);  // no-op when already of this size and type
  prepare(exposure);
  BlockMt19937_64 rng(exposure.noise_seed);  // std::mt19937_64's sequence, faster
  const GaussianTable& gauss = GaussianTable::instance();
  const bool shot_noise = scene_.electrons_per_dn > 0.0;
  const float read_sigma = noise_sigma_by_level_[0];
  float* value = value_row_.data();
  for (int y = 0; y < h; ++y) {
    row_irradiance(y, value);
    // Sensor noise: read noise, plus shot noise growing with the signal level.
    gauss.fill(rng, noise_row_.data(), noise_row_.size());
    const float* noise = noise_row_.data();
    if (shot_noise) {
      for (int x = 0; x < w; ++x) {
        const int level = std::clamp(static_cast<int>(value[x]), 0, 255);
        value[x] += noise_sigma_by_level_[level] * noise[x];
      }
    } else {
      for (int x = 0; x < w; ++x) {
        value[x] += read_sigma * noise[x];
      }
    }
    // 8-bit quantisation: round to nearest, clamped to 0..255. Clamped after the
    // conversion, in integers, so that the compiler vectorises it: a float clamp stays a
    // branchy scalar loop (its comparisons differ from maxps at -0 and NaN), and at a dark
    // eyepiece rim, where the noise straddles 0, it mispredicts every other pixel.
    auto* pixel = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const int level = static_cast<int>(value[x] + 0.5F);  // = (int)(clamp(v, 0, 255) + 0.5) after the clamp below
      pixel[x] = static_cast<std::uint8_t>(std::min(std::max(level, 0), 255));
    }
  }

  if (scene_.jpeg_quality > 0) {
    jpeg_.decode_grey(jpeg_.encode_grey(out, scene_.jpeg_quality), out);
  }
}

}  // namespace gyrod::sim
