// Scale calibration from one simulated frame: tick rows, zero, pitch, residuals.
#include "core/readout/scale_calibration.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "tests/core/readout/sim_frames.hpp"

namespace gyrod::core::readout {
namespace {

using testing::render_at;
using testing::scene_preset;

TEST(ScaleCalibration, FindsTickRowsZeroAndPitch) {
  struct Geometry {
    double zero;
    double pitch;
  };
  for (const Geometry g : {Geometry{320.0, 15.625}, Geometry{301.3, 14.37}, Geometry{133.7, 17.9}}) {
    auto scene = scene_preset("clean");
    scene.scale.zero_px = g.zero;
    scene.scale.px_per_incr = g.pitch;
    const ScaleCalibration cal = calibrate_scale(render_at(scene, 420.0), {});
    EXPECT_NEAR(cal.scale.zero_px, g.zero, 0.01) << g.zero;
    EXPECT_NEAR(cal.scale.px_per_incr, g.pitch, 0.001) << g.pitch;
    EXPECT_EQ(cal.scale.sign, 1);
    EXPECT_EQ(cal.zero_source, ZeroSource::labels);
    EXPECT_TRUE(cal.long_ticks_found);
    EXPECT_LT(cal.residual_rms_px, 0.02);
    EXPECT_LT(cal.zero_sd_px, 0.005);
    // The rows where every tick shows: inside the short ticks' rows.
    EXPECT_GE(cal.tick_rows.begin, scene.short_tick_top_px - 2);
    EXPECT_LE(cal.tick_rows.end, scene.tick_bottom_px + 2);
    EXPECT_GT(cal.tick_rows.size(), 30);
    EXPECT_NEAR(cal.tick_sigma_px, scene.tick_sigma_px, 0.05);
    EXPECT_GE(cal.ticks_used, static_cast<int>(640 / g.pitch) - 4);
    for (const TickMark& t : cal.ticks) {
      if (t.used) {
        EXPECT_NEAR(t.x_px, g.zero + g.pitch * t.index, 0.03);
      }
    }
  }
}

TEST(ScaleCalibration, HintAndSignComeFromTheCaller) {
  const auto scene = scene_preset("clean");
  ScaleCalibrationOptions options;
  options.zero_hint_px = 320.0 + 5 * 15.625 + 20.0;  // nearer the long tick at k = 5 than 10
  options.sign = -1;
  const ScaleCalibration cal = calibrate_scale(render_at(scene, 250.0), options);
  EXPECT_EQ(cal.zero_source, ZeroSource::hint);
  EXPECT_NEAR(cal.scale.zero_px, 320.0 + 5 * 15.625, 0.01);
  EXPECT_EQ(cal.scale.sign, -1);
  bool sign_noted = false;
  for (const auto& note : cal.notes) sign_noted = sign_noted || note.find("sign") != std::string::npos;
  EXPECT_TRUE(sign_noted);
}

TEST(ScaleCalibration, PointerCrossingTheTickRowsIsLeftOut) {
  const auto scene = scene_preset("hard");  // the pointer rows overlap the ticks; JPEG
  const ScaleCalibration cal = calibrate_scale(render_at(scene, 398.1), {});
  EXPECT_NEAR(cal.scale.zero_px, 320.0, 0.02);
  EXPECT_NEAR(cal.scale.px_per_incr, 15.625, 0.002);
  EXPECT_EQ(cal.zero_source, ZeroSource::labels);
  int wide = 0;
  for (const TickMark& t : cal.ticks) wide += !t.used && std::abs(t.x_px - 398.1) < 3.0 ? 1 : 0;
  EXPECT_EQ(wide, 1);
}

TEST(ScaleCalibration, GivenTickRowsAreUsed) {
  const auto scene = scene_preset("clean");
  ScaleCalibrationOptions options;
  options.tick_rows = {170, 210};
  const ScaleCalibration cal = calibrate_scale(render_at(scene, 300.0), options);
  EXPECT_EQ(cal.tick_rows.begin, 170);
  EXPECT_EQ(cal.tick_rows.end, 210);
  EXPECT_NEAR(cal.scale.zero_px, 320.0, 0.01);
}

TEST(ScaleCalibration, APitchMultipleThatCorrelatesBetterIsNotTaken) {
  // An eyepiece's barrel distortion about an off-centre point (the trust bench's
  // distortion scene, seed 44): with sub-pixel-sharp ticks the comb's autocorrelation
  // peaked at 29.4 px, nearly twice the 15.6 px pitch, and the proposal numbered two
  // ticks per increment. The neighbours' spacing gives the pitch.
  auto scene = scene_preset("clean");
  scene.distortion.k1 = -0.02426;
  scene.distortion.centre_dx_px = 31.945;
  scene.distortion.centre_dy_px = 1.795;
  scene.eyepiece.radius_px = 247.913;
  scene.eyepiece.centre_dx_px = -10.992;
  scene.eyepiece.centre_dy_px = 11.731;
  scene.eyepiece.edge_sigma_px = 3.165;
  scene.eyepiece.rim_vignetting = 0.32;
  const ScaleCalibration cal = calibrate_scale(render_at(scene, 370.0), {});
  EXPECT_NEAR(cal.scale.px_per_incr, scene.scale.px_per_incr, 0.02 * scene.scale.px_per_incr);
  EXPECT_NEAR(cal.scale.zero_px, scene.scale.zero_px, 1.0);
  EXPECT_LT(cal.residual_rms_px, 1.0);
  EXPECT_GE(cal.ticks_used, 25);
  for (std::size_t a = 0; a < cal.ticks.size(); ++a) {
    for (std::size_t b = a + 1; b < cal.ticks.size(); ++b) {
      if (cal.ticks[a].used && cal.ticks[b].used) {
        EXPECT_NE(cal.ticks[a].index, cal.ticks[b].index);
      }
    }
  }
}

TEST(ScaleCalibration, StrongDistortionNumbersEveryTickOnce) {
  // k1 = +-0.1 about a point 40 px off centre: the pitch changes by a tenth across the
  // image, and numbering by one pitch put two ticks near the rim on one increment (seen
  // on the trust bench). Numbered neighbour to neighbour, each increment has one tick
  // and the zero is where the display has it.
  for (const double k1 : {0.1, -0.1}) {
    for (const double dx : {40.0, -40.0}) {
      auto scene = scene_preset("clean");
      scene.distortion.k1 = k1;
      scene.distortion.centre_dx_px = dx;
      scene.distortion.centre_dy_px = -25.0;
      scene.eyepiece.radius_px = 270.0;
      const ScaleCalibration cal = calibrate_scale(render_at(scene, 250.0), {});
      EXPECT_GE(cal.ticks_used, 15) << k1 << " " << dx;
      EXPECT_NEAR(cal.scale.zero_px, scene.scale.zero_px, 0.5 * scene.scale.px_per_incr) << k1 << " " << dx;
      for (std::size_t a = 0; a < cal.ticks.size(); ++a) {
        for (std::size_t b = a + 1; b < cal.ticks.size(); ++b) {
          if (cal.ticks[a].used && cal.ticks[b].used) {
            EXPECT_LT(cal.ticks[a].index, cal.ticks[b].index) << k1 << " " << dx;
          }
        }
      }
    }
  }
}

TEST(ScaleCalibration, NoTicksOrBadFramesThrow) {
  auto scene = scene_preset("clean");
  scene.tick_depth = 0.0;
  EXPECT_THROW((void)calibrate_scale(render_at(scene, 300.0), {}), InputError);
  EXPECT_THROW((void)calibrate_scale(cv::Mat(), {}), InputError);
  EXPECT_THROW((void)calibrate_scale(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(9)), {}), InputError);
  ScaleCalibrationOptions outside;
  outside.tick_rows = {470, 500};
  EXPECT_THROW((void)calibrate_scale(render_at(scene_preset("clean"), 300.0), outside), InputError);
}

}  // namespace
}  // namespace gyrod::core::readout
