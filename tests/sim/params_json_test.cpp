#include "sim/params_json.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace gyrod::sim {
namespace {

TEST(ParamsJson, RoundTripsEveryField) {
  SimulationParams p;
  apply_signal_preset(p, "tape-zero");
  apply_scene_preset(p.scene, "hard");
  p.scene.polarity = Polarity::bright_on_dark;
  p.seed = 42;
  p.timing.jitter_s = 0.001;
  const nlohmann::json j = to_json(p);
  SimulationParams q;
  apply_json(q, j);
  EXPECT_EQ(to_json(q), j);
  EXPECT_EQ(j.at("scene").at("polarity"), "bright");
  EXPECT_EQ(q.signal.main.omega_rad_s, 0.074801);
}

TEST(ParamsJson, RoundTripsTheFieldScenes) {
  SimulationParams p;
  p.scene.distortion = {.k1 = -0.07, .k2 = 0.01, .centre_dx_px = 12.5, .centre_dy_px = -3.0};
  p.scene.eyepiece = {
      .radius_px = 250.0, .centre_dx_px = 4.0, .centre_dy_px = -2.0, .edge_sigma_px = 3.0, .rim_vignetting = 0.25};
  p.scene.graduation = {.error_incr = 0.015, .seed = 18446744073709551557ULL};
  p.scene.pointer_shape.kind = PointerKind::shadowed;
  p.scene.pointer_shape.shadow_offset_px = -2.0;
  p.scene.camera_roll_rad = 0.01;
  p.scene.camera_thermal_drift_px = 2.5;
  p.scene.camera_thermal_tau_s = 240.0;
  const nlohmann::json j = to_json(p);
  SimulationParams q;
  apply_json(q, j);
  EXPECT_EQ(to_json(q), j);
  EXPECT_EQ(j.at("scene").at("pointer_shape").at("kind"), "shadowed");
  EXPECT_EQ(q.scene.graduation.seed, 18446744073709551557ULL);
  EXPECT_EQ(q.scene.distortion.k1, -0.07);
  EXPECT_EQ(q.scene.eyepiece.radius_px, 250.0);
  EXPECT_EQ(q.scene.camera_thermal_tau_s, 240.0);
  // The defaults are those of the clean and hard scenes: no distortion, no eyepiece, a Gaussian pointer.
  const nlohmann::json d = to_json(SimulationParams{});
  EXPECT_EQ(d.at("scene").at("distortion").at("k1"), 0.0);
  EXPECT_EQ(d.at("scene").at("eyepiece").at("radius_px"), 0.0);
  EXPECT_EQ(d.at("scene").at("pointer_shape").at("kind"), "gaussian");
}

TEST(ParamsJson, FieldSceneOverridesByPath) {
  SimulationParams p;
  apply_override(p, "scene.pointer_shape.kind=bar");
  apply_override(p, "scene.distortion.k1=-0.05");
  apply_override(p, "scene.graduation.seed=9");
  EXPECT_EQ(p.scene.pointer_shape.kind, PointerKind::bar);
  EXPECT_EQ(p.scene.distortion.k1, -0.05);
  EXPECT_EQ(p.scene.graduation.seed, 9U);
  try {
    apply_override(p, "scene.pointer_shape.kind=triangle");
    FAIL() << "accepted an unknown pointer kind";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"shadowed\""), std::string::npos) << e.what();
  }
  EXPECT_EQ(p.scene.pointer_shape.kind, PointerKind::bar) << "a refused override changes nothing";
  EXPECT_THROW(apply_override(p, "scene.graduation.seed=-1"), InputError);
  EXPECT_THROW(apply_override(p, "scene.eyepiece.radius=3"), InputError);
}

TEST(ParamsJson, PatchKeepsOtherValues) {
  SimulationParams p;
  apply_json(p, nlohmann::json::parse(R"({"scene": {"read_noise_dn": 3.5}})"));
  EXPECT_EQ(p.scene.read_noise_dn, 3.5);
  EXPECT_EQ(p.scene.pointer_sigma_px, SceneParams{}.pointer_sigma_px);
}

TEST(ParamsJson, UnknownKeysAndWrongTypesNameTheKey) {
  SimulationParams p;
  try {
    apply_json(p, nlohmann::json::parse(R"({"scene": {"pointer_sigma": 1.5}})"));
    FAIL() << "accepted an unknown key";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.pointer_sigma"), std::string::npos) << e.what();
  }
  EXPECT_THROW(apply_json(p, nlohmann::json::parse(R"({"scene": {"width_px": "wide"}})")), InputError);
  EXPECT_THROW(apply_json(p, nlohmann::json::parse(R"({"scene": {"width_px": 1.5}})")), InputError);
  EXPECT_THROW(apply_json(p, nlohmann::json::parse(R"({"scene": 3})")), InputError);
}

TEST(ParamsJson, OverridesByPath) {
  SimulationParams p;
  apply_override(p, "signal.main.omega_rad_s=0.02");
  apply_override(p, "scene.polarity=bright");
  apply_override(p, "timing.fps=30");
  EXPECT_EQ(p.signal.main.omega_rad_s, 0.02);
  EXPECT_EQ(p.scene.polarity, Polarity::bright_on_dark);
  EXPECT_EQ(p.timing.fps, 30.0);
  EXPECT_THROW(apply_override(p, "scene.nonsense=1"), InputError);
  EXPECT_THROW(apply_override(p, "no-equals-sign"), InputError);
  EXPECT_THROW(apply_override(p, "scene..x=1"), InputError);
}

TEST(Presets, UnknownNamesAreRejected) {
  SimulationParams p;
  EXPECT_THROW(apply_signal_preset(p, "gyroscope"), InputError);
  EXPECT_THROW(apply_scene_preset(p.scene, "dirty"), InputError);
}

TEST(Presets, HardScenePutsTicksInsideThePointerRows) {
  SceneParams s;
  apply_scene_preset(s, "hard");
  EXPECT_LT(s.pointer_top_px, s.tick_bottom_px);
  EXPECT_GT(s.pointer_bottom_px, s.short_tick_top_px);
  EXPECT_EQ(s.jpeg_quality, 75);
  EXPECT_EQ(s.pointer_sigma_px, 1.5);
  EXPECT_EQ(s.read_noise_dn, 3.0);
  EXPECT_EQ(s.flicker_fraction, 0.02);
}

}  // namespace
}  // namespace gyrod::sim
