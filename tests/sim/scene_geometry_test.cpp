// Where the display's marks land in the image: the graduation error, the display <->
// image map (roll, shift, radial distortion) and the eyepiece's transmission.
#include "sim/scene_geometry.hpp"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace gyrod::sim {
namespace {

SceneParams warped_scene() {
  SceneParams s;
  s.distortion.k1 = -0.08;
  s.distortion.k2 = 0.01;
  s.distortion.centre_dx_px = 35.0;
  s.distortion.centre_dy_px = -20.0;
  s.camera_roll_rad = 0.015;
  return s;
}

TEST(Graduation, ErrorIsReproducibleFromItsSeedAndBounded) {
  Graduation g{.error_incr = 0.02, .seed = 77};
  Graduation same = g;
  Graduation other{.error_incr = 0.02, .seed = 78};
  double largest = 0.0;
  double sum = 0.0;
  int differ = 0;
  std::set<double> values;
  for (int k = -200; k <= 200; ++k) {
    const double e = graduation_error_incr(g, k);
    EXPECT_EQ(e, graduation_error_incr(same, k)) << "tick " << k;
    differ += e != graduation_error_incr(other, k) ? 1 : 0;
    largest = std::max(largest, std::abs(e));
    sum += e;
    values.insert(e);
  }
  EXPECT_LE(largest, 0.02);
  EXPECT_GT(largest, 0.019) << "uniform up to the amplitude";
  EXPECT_NEAR(sum / 401.0, 0.0, 0.003);
  EXPECT_EQ(values.size(), 401U) << "every tick has its own error";
  EXPECT_EQ(differ, 401);
  // Scaling the amplitude scales the errors: the pattern belongs to the seed.
  Graduation half{.error_incr = 0.01, .seed = 77};
  EXPECT_DOUBLE_EQ(graduation_error_incr(half, 13), 0.5 * graduation_error_incr(g, 13));
  EXPECT_EQ(graduation_error_incr(Graduation{}, 5), 0.0);
}

TEST(SceneGeometry, WithoutRollOrDistortionTheMapIsTheShift) {
  const SceneGeometry geometry{SceneParams{}};
  EXPECT_FALSE(geometry.warped());
  const Point2 p = geometry.image_point({321.25, 100.5}, 2.5);
  EXPECT_EQ(p.x, 323.75);
  EXPECT_EQ(p.y, 100.5);
  const Point2 q = geometry.display_point(p, 2.5);
  EXPECT_EQ(q.x, 321.25);
  EXPECT_EQ(geometry.tick_display_x_px(3), 320.0 + 3 * 15.625);
}

TEST(SceneGeometry, DisplayPointInvertsImagePoint) {
  const SceneGeometry geometry{warped_scene()};
  ASSERT_TRUE(geometry.warped());
  double worst = 0.0;
  for (double x = -20.0; x <= 660.0; x += 37.3) {
    for (double y = -10.0; y <= 490.0; y += 29.1) {
      const Point2 image = geometry.image_point({x, y}, 1.7);
      const Point2 back = geometry.display_point(image, 1.7);
      worst = std::max({worst, std::abs(back.x - x), std::abs(back.y - y)});
    }
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(SceneGeometry, BarrelDistortionPullsPointsTowardsItsCentre) {
  SceneParams s;
  s.distortion.k1 = -0.05;
  s.distortion.centre_dx_px = 20.0;
  const SceneGeometry geometry{s};
  const Point2 centre{340.0, 240.0};
  const Point2 at_centre = geometry.distort(centre);
  EXPECT_NEAR(at_centre.x, 340.0, 1e-12);
  // rho = 200 px / 400 px (half the diagonal of 640x480): factor 1 - 0.05 * 0.25.
  const Point2 far = geometry.distort({540.0, 240.0});
  EXPECT_NEAR(far.x, 340.0 + 200.0 * (1.0 - 0.05 * 0.25), 1e-9);
  EXPECT_NEAR(far.y, 240.0, 1e-12);
  s.distortion.k1 = 0.05;  // pincushion pushes outwards
  EXPECT_GT(SceneGeometry{s}.distort({540.0, 240.0}).x, 540.0);
}

TEST(SceneGeometry, RollTurnsTheDisplayAboutTheImageCentre) {
  SceneParams s;
  s.camera_roll_rad = 0.01;
  const SceneGeometry geometry{s};
  // A vertical line of the display leans by roll: 100 rows lower it is 1 px further left.
  const Point2 top = geometry.image_point({320.0, 140.0}, 0.0);
  const Point2 bottom = geometry.image_point({320.0, 240.0}, 0.0);
  EXPECT_NEAR(top.x - bottom.x, 100.0 * std::sin(0.01), 1e-9);
  EXPECT_NEAR(bottom.x, 320.0, 1e-12);  // the image centre stays put
}

TEST(SceneGeometry, RejectsADistortionThatFoldsTheImage) {
  SceneParams s;
  s.distortion.k1 = -0.3;
  EXPECT_THROW(SceneGeometry{s}, InputError);
  s.distortion.k1 = -0.1;
  s.distortion.centre_dx_px = 40.0;
  s.distortion.centre_dy_px = 30.0;
  EXPECT_NO_THROW(SceneGeometry{s});  // the benchmark's largest
  s.camera_roll_rad = 0.5;
  EXPECT_THROW(SceneGeometry{s}, InputError);
}

TEST(SceneGeometry, EyepieceTransmission) {
  SceneParams s;
  s.eyepiece.radius_px = 250.0;
  s.eyepiece.centre_dx_px = 10.0;
  s.eyepiece.edge_sigma_px = 3.0;
  s.eyepiece.rim_vignetting = 0.3;
  const SceneGeometry geometry{s};
  const double cx = 330.0;
  const double cy = 240.0;
  EXPECT_NEAR(geometry.eyepiece_transmission({cx, cy}), 1.0, 1e-12);
  EXPECT_NEAR(geometry.eyepiece_transmission({cx + 125.0, cy}), 1.0 - 0.3 * 0.25, 1e-12);
  // At the rim: half of the vignetted light (the soft edge's middle).
  EXPECT_NEAR(geometry.eyepiece_transmission({cx, cy + 250.0}), 0.5 * 0.7, 1e-12);
  const double rim = 1.0 - 0.3 * (253.0 / 250.0) * (253.0 / 250.0);
  EXPECT_NEAR(geometry.eyepiece_transmission({cx - 253.0, cy}), rim * 0.158655, 1e-5);  // one sigma out
  EXPECT_LT(geometry.eyepiece_transmission({cx + 265.0, cy}), 1e-6);
  EXPECT_EQ(SceneGeometry{SceneParams{}}.eyepiece_transmission({0.0, 0.0}), 1.0);
}

}  // namespace
}  // namespace gyrod::sim
