// The renderer's field scenes checked against their models: lens distortion and roll
// (ticks and the pointer where the map puts them), the eyepiece circle, the graduation
// error, the bar and shadowed pointers, and camera motion moving everything on the display.
// Their parameter checks are in display_renderer_test.cpp (RejectsInconsistentScenes).
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "sim/display_renderer.hpp"
#include "sim/measurement_simulator.hpp"
#include "sim/scene_geometry.hpp"

namespace gyrod::sim {
namespace {

// Flat white ground, no noise, no digits: only what a test draws.
SceneParams flat_scene() {
  SceneParams s;
  s.vignetting = 0.0;
  s.gradient = 0.0;
  s.digits = false;
  s.read_noise_dn = 0.0;
  return s;
}

FrameExposure pointer_at(double x_px, double shift_px = 0.0) {
  FrameExposure e;
  e.pointer_x_px[0] = x_px + shift_px;
  e.display_shift_px = shift_px;
  return e;
}

// Darkness-weighted centroid of one row of the irradiance over [x0 - half, x0 + half].
double row_centroid(const cv::Mat& light, int y, double x0, int half, double ground) {
  double weight = 0.0;
  double moment = 0.0;
  const int c = static_cast<int>(std::lround(x0));
  for (int x = c - half; x <= c + half; ++x) {
    const double dark = ground - light.at<float>(y, x);
    weight += dark;
    moment += dark * x;
  }
  return moment / weight;
}

// Image column, on image row y, where the display column is `display_x` (bisection on
// the inverse map: the display column grows along an image row).
double image_column(const SceneGeometry& g, double display_x, int y, double shift_px) {
  double lo = -50.0;
  double hi = 700.0;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g.display_point({mid, y + 0.5}, shift_px).x < display_x ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

SceneParams distorted_scene() {
  SceneParams s = flat_scene();
  s.distortion.k1 = -0.09;
  s.distortion.centre_dx_px = 37.0;
  s.distortion.centre_dy_px = -23.0;
  s.camera_roll_rad = 0.012;
  return s;
}

// Ticks 1 px wide (sigma): the centroid of a sampled line is exact only when the line is
// wide against a pixel (a 0.45 px line's centroid alone errs by +-0.006 px with its phase).
TEST(DisplayRendererScenes, DistortedTicksSitWhereTheModelPutsThem) {
  for (const double shift : {0.0, 2.3}) {
    SceneParams s = distorted_scene();
    s.tick_sigma_px = 1.0;
    DisplayRenderer renderer(s);
    cv::Mat light;
    renderer.render_irradiance(pointer_at(-100.0, shift), light);
    const SceneGeometry& g = renderer.geometry();
    double worst = 0.0;
    double largest_displacement = 0.0;
    for (int k = -14; k <= 14; k += 2) {
      for (const int y : {170, 190, 210}) {
        const double expected = image_column(g, g.tick_display_x_px(k), y, shift);
        worst = std::max(worst, std::abs(row_centroid(light, y, expected, 6, s.white_dn) - expected));
        largest_displacement = std::max(largest_displacement, std::abs(expected - (g.tick_display_x_px(k) + shift)));
      }
    }
    EXPECT_LT(worst, 0.002) << "shift " << shift << ": worst tick centroid error, px";
    EXPECT_GT(largest_displacement, 3.0) << "the distortion moved the outer ticks by pixels";
  }
}

TEST(DisplayRendererScenes, DistortedPointerSitsAtTheTruth) {
  SimulationParams p;
  p.scene = distorted_scene();
  p.timing.duration_s = 200.0;
  MeasurementSimulator simulator(p);
  DisplayRenderer renderer(p.scene);
  const SceneGeometry& g = renderer.geometry();
  cv::Mat light;
  for (const std::int64_t n : {0, 1300, 2600, 4000}) {
    const auto f = simulator.frame(n);
    ASSERT_TRUE(f);
    FrameExposure e = pointer_at(simulator.pointer_column_px(f->true_position_incr, 0.0));
    renderer.render_irradiance(e, light);
    const double display_x = g.display_x_px(f->true_position_incr);
    for (const int y : {245, 285, 325}) {
      const double expected = image_column(g, display_x, y, 0.0);
      EXPECT_NEAR(row_centroid(light, y, expected, 9, p.scene.white_dn), expected, 0.005)
          << "frame " << n << " row " << y;
    }
    // truth.csv's x_px: the centre line's column where it crosses the pointer rows' middle.
    const Point2 crossing = g.image_point({display_x, 285.0}, 0.0);
    EXPECT_NEAR(f->true_pointer_x_px, crossing.x, 1e-9);
    EXPECT_NEAR(f->true_pointer_x_px, image_column(g, display_x, static_cast<int>(crossing.y), 0.0), 0.03);
  }
}

TEST(DisplayRendererScenes, WarpedPointerSmearAveragesTheExposure) {
  const SceneParams s = distorted_scene();
  DisplayRenderer renderer(s);
  FrameExposure moving;
  moving.sample_count = 16;
  for (int i = 0; i < 16; ++i) moving.pointer_x_px[i] = 300.0 + 0.05 * i;  // 0.8 px smear
  cv::Mat light;
  renderer.render_irradiance(moving, light);
  const double expected = image_column(renderer.geometry(), 300.375, 280, 0.0);
  EXPECT_NEAR(row_centroid(light, 280, expected, 9, s.white_dn), expected, 0.005);
}

TEST(DisplayRendererScenes, EyepieceCircleDarkensTheRimAndCutsTheOuterTicks) {
  SceneParams s = flat_scene();
  s.tick_depth = 0.0;
  s.eyepiece.radius_px = 250.0;
  s.eyepiece.centre_dx_px = 12.0;
  s.eyepiece.centre_dy_px = -8.0;
  s.eyepiece.edge_sigma_px = 2.5;
  s.eyepiece.rim_vignetting = 0.3;
  DisplayRenderer renderer(s);
  cv::Mat light;
  renderer.render_irradiance(pointer_at(-100.0), light);
  // Along the row through the circle's centre (row 231: its centre at y = 231.5 = 240 - 8 - 0.5).
  const int y = 231;
  const double cx = 332.0;
  for (int x = 40; x < 640; x += 7) {
    const double expected = s.white_dn * renderer.geometry().eyepiece_transmission({x * 1.0, y + 0.5});
    ASSERT_NEAR(light.at<float>(y, x), expected < 200.0 * 1e-6 ? 0.0 : expected, 2e-4 * s.white_dn) << "column " << x;
  }
  // The edge (half the rim's light) lies at the radius: interpolate the crossing.
  const double half = 0.5 * s.white_dn * (1.0 - 0.3);
  for (int x = static_cast<int>(cx) + 240; x < 620; ++x) {
    const double a = light.at<float>(y, x);
    const double b = light.at<float>(y, x + 1);
    if (a >= half && b < half) {
      EXPECT_NEAR(x + (a - half) / (a - b) - cx, 250.0, 0.05);
      break;
    }
  }
  EXPECT_NEAR(light.at<float>(y, 332), s.white_dn, 1e-3);
  EXPECT_EQ(light.at<float>(y, 5), 0.0F);  // beyond the field stop: dark
  // The outer ticks are gone, the inner ones are there.
  s.tick_depth = 0.6;
  DisplayRenderer with_ticks(s);
  cv::Mat image;
  with_ticks.render(pointer_at(-100.0), image);
  const int tick_row = 190;
  const auto column = [](double x) { return static_cast<int>(std::lround(x)); };
  EXPECT_LT(image.at<std::uint8_t>(tick_row, 320), 120);                       // tick 0
  EXPECT_LT(image.at<std::uint8_t>(tick_row, column(320 - 17 * 15.625)), 5);   // tick -17: beyond the circle
  EXPECT_GT(image.at<std::uint8_t>(tick_row, column(327 + 3 * 15.625)), 150);  // bare scale between ticks
}

TEST(DisplayRendererScenes, GraduationErrorMovesEachTickByItsOwnError) {
  SceneParams s = flat_scene();
  s.tick_sigma_px = 1.0;  // wide enough for an exact centroid
  s.graduation.error_incr = 0.1;
  s.graduation.seed = 4242;
  DisplayRenderer renderer(s);
  DisplayRenderer same(s);
  cv::Mat light;
  cv::Mat again;
  renderer.render_irradiance(pointer_at(-100.0), light);
  same.render_irradiance(pointer_at(-100.0), again);
  EXPECT_EQ(cv::norm(light, again, cv::NORM_INF), 0.0) << "reproducible from its seed";
  double worst = 0.0;
  double largest_error_px = 0.0;
  for (int k = -18; k <= 18; ++k) {
    const double x = renderer.geometry().tick_display_x_px(k);
    EXPECT_NEAR(x, 320.0 + 15.625 * (k + graduation_error_incr(s.graduation, k)), 1e-9);
    worst = std::max(worst, std::abs(row_centroid(light, 190, x, 6, s.white_dn) - x));
    largest_error_px = std::max(largest_error_px, std::abs(x - (320.0 + 15.625 * k)));
  }
  EXPECT_LT(worst, 0.001);
  EXPECT_GT(largest_error_px, 1.2);  // up to 0.1 incr = 1.56 px: the pattern shows
  s.graduation.seed = 4243;
  DisplayRenderer other(s);
  other.render_irradiance(pointer_at(-100.0), again);
  EXPECT_GT(cv::norm(light, again, cv::NORM_INF), 10.0) << "another seed, another pattern";
}

// Width of the pointer between its half-depth points on one row.
double half_depth_width(const cv::Mat& light, int y, double ground) {
  double darkest = ground;
  for (int x = 0; x < light.cols; ++x) darkest = std::min(darkest, static_cast<double>(light.at<float>(y, x)));
  const double half = 0.5 * (ground + darkest);
  double left = NAN;
  double right = NAN;
  for (int x = 1; x < light.cols; ++x) {
    const double a = light.at<float>(y, x - 1);
    const double b = light.at<float>(y, x);
    if (std::isnan(left) && a >= half && b < half) left = x - 1 + (a - half) / (a - b);
    if (!std::isnan(left) && a < half && b >= half) right = x - 1 + (half - a) / (b - a);
  }
  return right - left;
}

TEST(DisplayRendererScenes, BarPointerIsFlatAndCentredOnTheTruth) {
  SceneParams s = flat_scene();
  s.tick_depth = 0.0;
  s.pointer_shape.kind = PointerKind::bar;
  s.pointer_shape.bar_width_px = 3.5;
  s.pointer_shape.bar_edge_sigma_px = 0.5;
  for (const bool warped : {false, true}) {
    if (warped) {
      s.distortion.k1 = 0.06;
      s.distortion.centre_dx_px = -30.0;
    }
    DisplayRenderer renderer(s);
    cv::Mat light;
    double worst = 0.0;
    for (int i = 0; i < 10; ++i) {
      const double display_x = 290.0 + 0.1 * i + 0.013;
      renderer.render_irradiance(pointer_at(display_x), light);
      const double expected = image_column(renderer.geometry(), display_x, 270, 0.0);
      worst = std::max(worst, std::abs(row_centroid(light, 270, expected, 9, s.white_dn) - expected));
    }
    EXPECT_LT(worst, 0.002) << (warped ? "warped" : "flat");
    if (!warped) {
      EXPECT_NEAR(half_depth_width(light, 270, s.white_dn), 3.5, 0.1);  // interpolated between pixels
      // Flat: the middle pixel is covered fully (depth 0.5 of the 200 DN ground).
      EXPECT_NEAR(light.at<float>(270, 291), 100.0, 1.0);
    }
  }
}

TEST(DisplayRendererScenes, ShadowedPointerIsAsymmetricWithItsPeakAtTheTruth) {
  SceneParams s = flat_scene();
  s.tick_depth = 0.0;
  s.pointer_shape.kind = PointerKind::shadowed;
  s.pointer_shape.right_sigma_px = 1.9;
  s.pointer_shape.shadow_depth = 0.2;
  s.pointer_shape.shadow_offset_px = 2.5;
  s.pointer_shape.shadow_sigma_px = 2.0;
  DisplayRenderer renderer(s);
  cv::Mat light;
  renderer.render_irradiance(pointer_at(300.0), light);
  const int y = 280;
  int darkest = 0;
  for (int x = 280; x < 320; ++x) {
    if (light.at<float>(y, x) < light.at<float>(y, darkest)) darkest = x;
  }
  EXPECT_NEAR(darkest, 300, 1) << "the line's peak is the pointer's position";
  const double centroid = row_centroid(light, y, 300.0, 14, s.white_dn);
  EXPECT_GT(centroid - 300.0, 0.5) << "the shadow and the wider right flank pull the centroid right";
  EXPECT_LT(light.at<float>(y, 303), light.at<float>(y, 297)) << "darker on the shadow's side";
  s.pointer_shape.shadow_offset_px = -2.5;
  s.pointer_shape.right_sigma_px = 0.0;  // symmetric line, shadow to the left
  DisplayRenderer left(s);
  left.render_irradiance(pointer_at(300.0), light);
  EXPECT_LT(row_centroid(light, y, 300.0, 14, s.white_dn) - 300.0, -0.3);
}

// Camera motion moves the display: ticks, digits and pointer shift together, the camera's
// own light (vignetting, eyepiece) stays.
TEST(DisplayRendererScenes, CameraStepMovesTicksDigitsAndPointerTogether) {
  SimulationParams p;
  p.scene = flat_scene();
  p.scene.digits = true;
  p.timing.duration_s = 20.0;
  SimulationParams stepped = p;
  stepped.scene.camera_step_px = 3.0;
  stepped.scene.camera_step_time_s = 5.0;
  MeasurementSimulator still(p);
  MeasurementSimulator knocked(stepped);
  cv::Mat a;
  cv::Mat b;
  const auto f = still.frame(200);  // t = 8 s: after the step
  const auto g = knocked.frame(200);
  ASSERT_TRUE(f && g);
  EXPECT_DOUBLE_EQ(g->true_pointer_x_px, f->true_pointer_x_px + 3.0);
  still.render(*f, a);
  knocked.render(*g, b);
  const cv::Rect inner(20, 0, a.cols - 40, a.rows);
  cv::Mat a_moved(a.size(), a.type(), cv::Scalar(200));
  a.colRange(0, a.cols - 3).copyTo(a_moved.colRange(3, a.cols));
  EXPECT_LE(cv::norm(a_moved(inner), b(inner), cv::NORM_INF), 1.0);
  EXPECT_GT(cv::norm(a(inner), b(inner), cv::NORM_INF), 50.0);
}

TEST(DisplayRendererScenes, ThermalDriftApproachesItsAmplitude) {
  SimulationParams p;
  p.scene.camera_thermal_drift_px = 2.0;
  p.scene.camera_thermal_tau_s = 100.0;
  p.scene.camera_drift_px_per_s = 0.001;
  p.timing.duration_s = 900.0;
  MeasurementSimulator sim(p);
  EXPECT_EQ(sim.display_shift_at(0.0), 0.0);
  EXPECT_NEAR(sim.display_shift_at(100.0), 2.0 * (1.0 - std::exp(-1.0)) + 0.1, 1e-12);
  EXPECT_NEAR(sim.display_shift_at(900.0), 2.0 * (1.0 - std::exp(-9.0)) + 0.9, 1e-12);
  const auto f = sim.frame(25 * 300);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->display_shift_px, sim.display_shift_at(f->true_t_s), 1e-12);
}

}  // namespace
}  // namespace gyrod::sim
