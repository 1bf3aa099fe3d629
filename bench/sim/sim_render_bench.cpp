// Simulator speed: frames rendered per second on one core, 640x480 and
// 1280x720, clean and hard scenes. Target: >= 500 frames/s at 640x480 (clean).
// Also the field scenes: a bar pointer, distortion with an eyepiece and roll (warped,
// still camera), and distortion with drift (the scale layer rebuilt every frame).
#include <benchmark/benchmark.h>

#include "sim/measurement_simulator.hpp"

namespace {

using gyrod::sim::MeasurementSimulator;
using gyrod::sim::SimulationParams;

void render_frames(benchmark::State& state, SimulationParams params) {
  params.timing.duration_s = 3600.0;
  MeasurementSimulator simulator(params);
  cv::Mat image;
  std::int64_t sequence = 0;
  for (auto _ : state) {
    auto frame = simulator.frame(sequence++ % simulator.nominal_frame_count());
    simulator.render(*frame, image);
    benchmark::DoNotOptimize(image.data);
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_render_640x480_clean(benchmark::State& state) {
  render_frames(state, SimulationParams{});
}

void BM_render_640x480_hard(benchmark::State& state) {
  SimulationParams p;
  gyrod::sim::apply_scene_preset(p.scene, "hard");
  render_frames(state, p);
}

void BM_render_640x480_clean_shot_noise_defocus_drift(benchmark::State& state) {
  SimulationParams p;
  p.scene.electrons_per_dn = 20.0;
  p.scene.defocus_sigma_px = 1.0;
  p.scene.camera_drift_px_per_s = 0.01;  // re-renders the digits every frame
  render_frames(state, p);
}

void BM_render_1280x720_clean(benchmark::State& state) {
  SimulationParams p;
  p.scene.width_px = 1280;
  p.scene.height_px = 720;
  p.scene.scale.zero_px = 640.0;
  render_frames(state, p);
}

void BM_render_640x480_bar_pointer(benchmark::State& state) {
  SimulationParams p;
  p.scene.pointer_shape.kind = gyrod::sim::PointerKind::bar;
  render_frames(state, p);
}

void BM_render_640x480_distortion_eyepiece_roll(benchmark::State& state) {
  SimulationParams p;
  p.scene.distortion.k1 = -0.1;
  p.scene.distortion.centre_dx_px = 40.0;
  p.scene.distortion.centre_dy_px = -30.0;
  p.scene.eyepiece.radius_px = 260.0;
  p.scene.camera_roll_rad = 0.02;
  render_frames(state, p);
}

void BM_render_640x480_distortion_drift(benchmark::State& state) {
  SimulationParams p;
  p.scene.distortion.k1 = 0.1;
  p.scene.camera_drift_px_per_s = 0.01;
  render_frames(state, p);
}

BENCHMARK(BM_render_640x480_clean)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_render_640x480_bar_pointer)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_render_640x480_distortion_eyepiece_roll)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_render_640x480_distortion_drift)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_render_640x480_hard)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_render_640x480_clean_shot_noise_defocus_drift)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_render_1280x720_clean)->Unit(benchmark::kMillisecond);

}  // namespace
