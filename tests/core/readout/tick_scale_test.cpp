// The tick-referenced scale through the readout: the pointer read against the ticks of
// the same frames, on simulated displays that move in the camera's view.
#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "core/readout/pointer_readout.hpp"
#include "core/readout/tick_geometry.hpp"
#include "tests/core/readout/sim_frames.hpp"

namespace gyrod::core::readout {
namespace {

using testing::config_for;
using testing::scene_preset;

// Clean scene: the pointer's own bound is ~0.0027 px; the tick scale may add a little.
constexpr double kTickCleanTolerancePx = 0.012;

struct Camera {
  PointerReadout readout;
  testing::FrameMaker frames;
  int frame = 0;

  Camera(const sim::SceneParams& scene, const ReadoutConfig& config) : readout(config), frames(scene) {}

  // The gyro at u, the display shifted by shift_px in the camera's view.
  PointerReading at(const sim::SceneParams& scene, double u, double shift_px) {
    const double x_display = scene.scale.zero_px + scene.scale.sign * scene.scale.px_per_incr * u;
    return readout.process(frames.at(x_display, 1000 + static_cast<std::uint64_t>(frame++), shift_px));
  }
};

double swing(int i) {
  return 4.0 * std::sin(0.05 * i);
}

TEST(TickScale, ReadsThroughTheTicksFromTheFirstFrame) {
  // The reference comes from the first frame, then from the average of the first
  // reference_frames frames: readings throughout, continuous across the refinement.
  const auto scene = scene_preset("clean");
  auto config = config_for(scene, ScaleMode::ticks);
  Camera run(scene, config);
  const int reference = config.shift.reference_frames;
  struct Early {
    double u, position_px, camera_shift_px;
  };
  std::vector<Early> early;  // read through the provisional map
  for (int i = 0; i < reference + 40; ++i) {
    const double u = swing(i);
    const PointerReading r = run.at(scene, u, 0.0);
    ASSERT_TRUE(r.ok()) << i << ": " << name(r.status);
    EXPECT_EQ(r.scale_mode, ScaleMode::ticks);
    EXPECT_NEAR(r.position_incr, u, kTickCleanTolerancePx / scene.scale.px_per_incr) << i;
    EXPECT_GT(r.sigma_incr, 0.0);
    EXPECT_LT(r.sigma_incr, 0.01 / scene.scale.px_per_incr);
    EXPECT_NEAR(r.camera_shift_px, 0.0, 0.01);
    EXPECT_TRUE(r.scale_sigma_incr >= 0.0 && r.scale_sigma_incr < 1e-4) << r.scale_sigma_incr;
    // Provisional (not for the fit: daemon/fit_feed.cpp) until the averaged reference replaces the first frame's.
    EXPECT_EQ(run.readout.scale_provisional(), i < reference - 1) << i;
    if (run.readout.scale_provisional()) {
      // Through the map in use: the reading itself.
      EXPECT_NEAR(run.readout.reconverted_incr(r.position_px, r.camera_shift_px), r.position_incr, 1e-9) << i;
      early.push_back({u, r.position_px, r.camera_shift_px});
    }
  }
  // The early readings through the averaged map (what the fit gets: daemon/fit_feed.cpp).
  ASSERT_EQ(early.size(), static_cast<std::size_t>(reference - 1));
  for (const Early& e : early) {
    EXPECT_NEAR(run.readout.reconverted_incr(e.position_px, e.camera_shift_px), e.u,
                kTickCleanTolerancePx / scene.scale.px_per_incr);
  }
  EXPECT_EQ(run.readout.tick_scale().state(), TickScaleState::ready);
  EXPECT_EQ(run.readout.tick_scale().geometry_fit().model, GeometryModel::linear);
  // The tick rows were found in the first frame: where every tick shows.
  EXPECT_GE(run.readout.tick_rows().begin, scene.short_tick_top_px - 2);
  EXPECT_LE(run.readout.tick_rows().end, scene.tick_bottom_px + 2);
  EXPECT_NEAR(run.readout.tick_scale().zero_offset_px(), 0.0, 0.01);
  EXPECT_NEAR(run.readout.tick_scale().pitch_ratio(), 1.0, 1e-3);
  // The map's uncertainty as a field over the readings (core/fit/systematic_field.hpp):
  // built twice (first frame, then the average), its modes' root-sum-square is the
  // map's sigma, and its last mode, the ticks' misfit about the map, is small on a clean display.
  EXPECT_EQ(run.readout.scale_generation(), 2);
  const fit::SystematicField field = run.readout.scale_error_field();
  ASSERT_FALSE(field.empty());
  EXPECT_GE(field.modes(), 3);
  for (double u : {-3.0, 0.0, 2.5}) {
    std::array<double, fit::SystematicField::kMaxModes> e{};
    field.values(u, e);
    double sum = 0.0;
    for (int m = 0; m + 1 < field.modes(); ++m) sum += e[static_cast<std::size_t>(m)] * e[static_cast<std::size_t>(m)];
    const double s = run.readout.scale_sigma_incr(u);
    EXPECT_NEAR(std::sqrt(sum), s, 0.05 * s + 1e-7) << u;
    EXPECT_LT(std::abs(e[static_cast<std::size_t>(field.modes() - 1)]), 1e-3) << u;
  }
}

TEST(TickScale, ReadingsHeldThroughTheFirstFrameStayRightWhenTheCameraDriftsWhileTheReferenceIsAveraged) {
  // A camera drifting while the first frames are averaged: the averaged ticks sit at
  // those frames' mean shift, not at the first frame's. The readings held through the
  // first frame's map (converted again for the fit) and camera_shift_px must still be
  // referred to the first frame; before, both were off by that mean shift.
  const auto scene = scene_preset("clean");
  Camera run(scene, config_for(scene, ScaleMode::ticks));
  const int reference = run.readout.config().shift.reference_frames;
  constexpr double kDriftPxPerFrame = 0.0015;  // the whole average within the refinement's 0.05 px
  struct Early {
    double u, position_px, camera_shift_px;
  };
  std::vector<Early> early;
  for (int i = 0; i < reference + 40; ++i) {
    const double u = swing(i);
    const double shift = kDriftPxPerFrame * i;
    const PointerReading r = run.at(scene, u, shift);
    ASSERT_TRUE(r.ok()) << i << ": " << name(r.status);
    if (run.readout.scale_provisional()) early.push_back({u, r.position_px, r.camera_shift_px});
    if (i >= reference) {
      EXPECT_NEAR(r.camera_shift_px, shift, 0.005) << i;
      EXPECT_NEAR(r.position_incr, u, kTickCleanTolerancePx / scene.scale.px_per_incr) << i;
    }
  }
  ASSERT_EQ(early.size(), static_cast<std::size_t>(reference - 1));
  // Averaged over the held readings, their own noise (~0.003 px each) is 0.001 px: the
  // mean shift of the averaged frames (0.018 px) would stand out.
  double sum_error_px = 0.0;
  for (const Early& e : early) {
    sum_error_px += (run.readout.reconverted_incr(e.position_px, e.camera_shift_px) - e.u) * scene.scale.px_per_incr;
  }
  EXPECT_NEAR(sum_error_px / static_cast<double>(early.size()), 0.0, 0.004);
}

TEST(TickScale, AStraightCameraRarelyGetsARollItDoesNotHave) {
  // The roll comes from the ticks' tilts between bands and is carried into the pointer
  // rows, 80-110 rows below: a spurious one is a map error there that the selected
  // model's sigma does not hold (it is kept only when >= 3.5 of its sigmas). With two
  // tilts per tick against one top band, taken as independent, the F-test overstated
  // the roll's significance: 5 of 300 clean trust-bench runs got one (1.7 %, nominal
  // ~0.1 %), and those means were 4 sigma off. Fixed noise seeds: deterministic.
  const auto scene = scene_preset("clean");
  auto config = config_for(scene, ScaleMode::ticks);
  config.shift.reference_frames = 1;  // the first frame's map: one noise draw per seed
  testing::FrameMaker frames(scene);
  constexpr int kSeeds = 500;
  int rotated = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    PointerReadout readout(config);
    const double x_display = scene.scale.zero_px + scene.scale.sign * scene.scale.px_per_incr * 2.3;
    const PointerReading r = readout.process(frames.at(x_display, 7000 + static_cast<std::uint64_t>(seed)));
    ASSERT_TRUE(r.ok()) << seed;
    ASSERT_EQ(readout.tick_scale().state(), TickScaleState::ready) << seed;
    if (readout.tick_scale().geometry_fit().model != GeometryModel::linear) ++rotated;
  }
  // Nominal p ~ 7e-4 per draw: 0.35 expected in 500; before, ~8.
  EXPECT_LE(rotated, 3) << "of " << kSeeds;
}

TEST(TickScale, AKnockedCameraDoesNotMoveTheReading) {
  const auto scene = scene_preset("clean");
  Camera ticks(scene, config_for(scene, ScaleMode::ticks));
  auto linear_config = config_for(scene, ScaleMode::linear);
  Camera linear(scene, linear_config);
  const int reference = ticks.readout.config().shift.reference_frames;
  for (int i = 0; i < reference + 80; ++i) {
    const double u = swing(i);
    const double shift = i < reference + 30 ? 0.0 : 2.5;  // knocked by 2.5 px
    const PointerReading r = ticks.at(scene, u, shift);
    const PointerReading l = linear.at(scene, u, shift);
    if (i < reference) continue;
    ASSERT_TRUE(r.ok()) << i << ": " << name(r.status);
    EXPECT_NEAR(r.position_incr, u, kTickCleanTolerancePx / scene.scale.px_per_incr) << i;
    EXPECT_NEAR(r.camera_shift_px, shift, 0.01) << i;
    EXPECT_EQ(r.camera_moved, shift > 0.0);
    ASSERT_TRUE(l.ok());
    // The linear scale sees the knock as a jump of the gyro; it reports the same shift.
    EXPECT_NEAR(l.position_incr, u + shift / scene.scale.px_per_incr, kTickCleanTolerancePx / scene.scale.px_per_incr);
    EXPECT_NEAR(l.camera_shift_px, shift, 0.01) << i;
  }
}

TEST(TickScale, FollowsADriftingCamera) {
  const auto scene = scene_preset("clean");
  Camera run(scene, config_for(scene, ScaleMode::ticks));
  const int reference = run.readout.config().shift.reference_frames;
  for (int i = 0; i < reference + 200; ++i) {
    const double u = swing(i);
    const double shift = i < reference ? 0.0 : 0.03 * (i - reference);  // 6 px in 200 frames, past a pitch/3
    const PointerReading r = run.at(scene, u, shift);
    if (i < reference) continue;
    ASSERT_TRUE(r.ok()) << i << ": " << name(r.status);
    EXPECT_NEAR(r.position_incr, u, kTickCleanTolerancePx / scene.scale.px_per_incr) << i;
    EXPECT_NEAR(r.camera_shift_px, shift, 0.01) << i;
  }
}

TEST(TickScale, TicksInsideThePointerRowsAndUnderAStillPointer) {
  // The hard scene: ticks cross the pointer rows, JPEG, flicker. The pointer stands
  // still while the reference is learned (as in tracking), hiding the ticks under it.
  const auto scene = scene_preset("hard");
  Camera run(scene, config_for(scene, ScaleMode::ticks));
  const int reference = run.readout.config().shift.reference_frames;
  double worst = 0.0;
  int read = 0;
  for (int i = 0; i < reference + 60; ++i) {
    const double u = i < reference ? 0.37 : 0.37 + swing(i - reference);
    const double shift = i < reference + 30 ? 0.0 : -1.7;
    const PointerReading r = run.at(scene, u, shift);
    if (i < reference || !r.ok()) continue;
    ++read;
    worst = std::max(worst, std::abs(r.position_incr - u));
  }
  EXPECT_EQ(run.readout.tick_scale().state(), TickScaleState::ready) << run.readout.tick_scale().reason();
  EXPECT_GE(read, 55);
  EXPECT_LT(worst, 0.06 / scene.scale.px_per_incr);
}

TEST(TickScale, NoTicksFallsBackToTheLinearScaleAndSaysSo) {
  auto scene = scene_preset("clean");
  scene.tick_depth = 0.0;
  scene.digits = false;
  Camera run(scene, config_for(scene, ScaleMode::ticks));
  PointerReading r;
  for (int i = 0; i < 3; ++i) r = run.at(scene, 1.0, 0.0);
  ASSERT_TRUE(r.ok()) << name(r.status);
  EXPECT_EQ(r.scale_mode, ScaleMode::linear);
  EXPECT_TRUE(std::isnan(r.camera_shift_px));
  EXPECT_NE(run.readout.tick_scale().state(), TickScaleState::ready);
  EXPECT_NEAR(r.position_incr, 1.0, kTickCleanTolerancePx / scene.scale.px_per_incr);
}

TEST(TickScale, TheConfiguredZeroLabelsTheTicks) {
  // The config's zero_px is a tick and a half off the display's zero: the tick nearest
  // it is taken as zero, and the offset is reported.
  const auto scene = scene_preset("clean");
  auto config = config_for(scene, ScaleMode::ticks);
  config.scale.zero_px = scene.scale.zero_px + 0.4 * scene.scale.px_per_incr;
  Camera run(scene, config);
  PointerReading r;
  for (int i = 0; i < config.shift.reference_frames + 2; ++i) r = run.at(scene, 2.0, 0.0);
  ASSERT_TRUE(r.ok()) << name(r.status);
  EXPECT_NEAR(r.position_incr, 2.0, kTickCleanTolerancePx / scene.scale.px_per_incr);
  EXPECT_NEAR(run.readout.tick_scale().zero_offset_px(), 0.4 * scene.scale.px_per_incr, 0.02);
}

TEST(TickScale, APitchThatLabelsAnotherScaleGivesNoReading) {
  // [scale].px_per_incr twice or half the display's: the walk numbers every second tick
  // (or each tick twice) and the map fits as well as the right one. The ticks between
  // (or the skipped labels) give it away: no reading, and no linear fallback through
  // that pitch. A pitch a few per cent off only seeds the walk: it reads.
  const auto scene = scene_preset("clean");
  struct Case {
    double factor;
    bool contradicted;
  };
  for (const Case c : {Case{2.0, true}, Case{0.5, true}, Case{3.0, true}, Case{1.04, false}, Case{0.96, false}}) {
    auto config = config_for(scene, ScaleMode::ticks);
    config.scale.px_per_incr = c.factor * scene.scale.px_per_incr;
    Camera run(scene, config);
    PointerReading r;
    for (int i = 0; i < config.shift.reference_frames + 2; ++i) r = run.at(scene, 2.0, 0.0);
    EXPECT_EQ(run.readout.tick_scale().labelling_contradicted(), c.contradicted)
        << c.factor << " state " << name(run.readout.tick_scale().state()) << " ticks "
        << run.readout.tick_scale().reference_ticks() << " reason " << run.readout.tick_scale().reason() << " pos "
        << r.position_incr << " mode " << name(r.scale_mode);
    if (c.contradicted) {
      EXPECT_EQ(r.status, ReadoutStatus::no_scale) << c.factor;
      EXPECT_TRUE(std::isnan(r.position_incr)) << c.factor;
      EXPECT_NE(run.readout.tick_scale().reason().find("scale.px_per_incr"), std::string_view::npos) << c.factor;
    } else {
      ASSERT_TRUE(r.ok()) << c.factor << ": " << name(r.status);
      EXPECT_NEAR(r.position_incr, 2.0, kTickCleanTolerancePx / scene.scale.px_per_incr) << c.factor;
    }
  }
}

TEST(TickScale, TheTickRowsHoldEveryTickUnderDistortion) {
  // Pincushion distortion about a point off centre bends the display's lines: the comb's
  // edge rows hold the ticks only near the image's sides. Rows in which ticks are missing
  // moved those ticks' band centres by their tilt, and the map, extrapolated to the
  // pointer rows through the tilts, 0.004-0.015 px off with a sigma of 0.002 (7 sigma).
  auto scene = scene_preset("clean");
  scene.distortion.k1 = 0.08;
  scene.distortion.centre_dx_px = -30.0;
  scene.distortion.centre_dy_px = 20.0;
  Camera run(scene, config_for(scene, ScaleMode::ticks));
  for (int i = 0; i < run.readout.config().shift.reference_frames + 2; ++i) (void)run.at(scene, 2.0 + 0.02 * i, 0.0);
  const TickScale& ticks = run.readout.tick_scale();
  ASSERT_EQ(ticks.state(), TickScaleState::ready);
  // The short ticks span display rows [165, 215); bent, fewer rows hold them all.
  EXPECT_GE(run.readout.tick_rows().begin, scene.short_tick_top_px);
  EXPECT_LE(run.readout.tick_rows().end, scene.tick_bottom_px);
  // The map in the pointer rows against the scene's (the simulator's row r is centred
  // at y = r + 0.5, gyrod's at y = r).
  GeometryVector truth_params = GeometryVector::Zero();
  truth_params[0] = scene.scale.zero_px;
  truth_params[1] = scene.scale.px_per_incr;
  truth_params[3] = 0.5 * scene.width_px + scene.distortion.centre_dx_px;
  truth_params[4] = 0.5 * scene.height_px + scene.distortion.centre_dy_px - 0.5;
  truth_params[5] = scene.distortion.k1;
  const TickGeometry truth(truth_params, 0.0, 0.5 * std::hypot(scene.width_px, scene.height_px));
  const PixelRange pointer_rows{scene.pointer_top_px, scene.pointer_bottom_px};
  for (const double j : {-6.0, 0.0, 3.0, 6.0}) {
    const double error_px =
        ticks.geometry_fit().geometry.band_column(j, pointer_rows) - truth.band_column(j, pointer_rows);
    const double sigma_px = ticks.map_sigma_incr(j) * scene.scale.px_per_incr;
    EXPECT_LT(std::abs(error_px), 3.0 * sigma_px) << "j " << j << ": " << error_px << " px, sigma " << sigma_px;
  }
}

TEST(TickScale, ThePointerIsReadInTheRowsThatHoldIt) {
  // Barrel distortion about a point above the centre: the pointer's lower end bends up
  // out of pointer.rows (set to its length, as a surveyor would). Read over all the rows
  // but converted as if it filled them, it was 8e-4 incr off at 6 incr from zero (the
  // line's tilt times the missing rows' offset). The readout drops such end rows.
  auto scene = scene_preset("clean");
  scene.distortion.k1 = -0.0937;
  scene.distortion.centre_dx_px = -23.6;
  scene.distortion.centre_dy_px = -28.2;
  Camera run(scene, config_for(scene, ScaleMode::ticks));
  for (int i = 0; i < run.readout.config().shift.reference_frames + 5; ++i)
    (void)run.at(scene, 4.0 * std::sin(0.2 * i), 0.0);
  EXPECT_EQ(run.readout.pointer_rows().begin, scene.pointer_top_px);
  EXPECT_LT(run.readout.pointer_rows().end, scene.pointer_bottom_px);
  EXPECT_GT(run.readout.pointer_rows().size(), (scene.pointer_bottom_px - scene.pointer_top_px) * 9 / 10);
  for (const double u : {-6.0, -3.0, 3.0, 6.0}) {
    double sum = 0.0;
    for (int k = 0; k < 4; ++k) {
      const PointerReading r = run.at(scene, u + 0.05 * k, 0.0);
      ASSERT_TRUE(r.ok()) << u << ": " << name(r.status);
      sum += r.position_incr - (u + 0.05 * k);
    }
    EXPECT_LT(std::abs(sum / 4.0), 3e-4) << "u " << u;
  }
  // Undistorted, the pointer fills pointer.rows: they stay.
  const auto clean = scene_preset("clean");
  Camera straight(clean, config_for(clean, ScaleMode::ticks));
  for (int i = 0; i < 3; ++i) (void)straight.at(clean, 1.0, 0.0);
  EXPECT_EQ(straight.readout.pointer_rows().begin, clean.pointer_top_px);
  EXPECT_EQ(straight.readout.pointer_rows().end, clean.pointer_bottom_px);
}

}  // namespace
}  // namespace gyrod::core::readout
