#include "daemon/pipeline_settings.hpp"

#include <algorithm>

#include "capture/fault_plan.hpp"
#include "capture/pixel_format.hpp"
#include "config/readout_settings.hpp"
#include "config/source_uri.hpp"
#include "core/error.hpp"
#include "sim/measurement_simulator.hpp"

namespace gyrod::daemon {

namespace {

capture::Pacing to_capture_pacing(const config::Pacing& pacing) {
  switch (pacing.mode) {
    case config::Pacing::Mode::max:
      return capture::Pacing::as_fast_as_possible();
    case config::Pacing::Mode::factor:
      return capture::Pacing{capture::Pacing::Mode::timestamps, pacing.factor};
    case config::Pacing::Mode::realtime:
      break;
  }
  return capture::Pacing::realtime();
}

}  // namespace

sim::SimulationParams simulation_params(const config::Config& config) {
  sim::SimulationParams params;
  sim::apply_signal_preset(params, config.sim.preset);
  sim::apply_scene_preset(params.scene, config.sim.scene);
  params.seed = config.sim.seed;
  params.timing.duration_s = config.sim.duration_s;
  params.timing.fps = config.sim.fps;
  // The preset's exposure (20 ms) must fit a frame: above 50 fps it is the frame time.
  params.timing.exposure_s = std::min(params.timing.exposure_s, 1.0 / params.timing.fps);
  return params;
}

std::string capture_source(const config::Config& config) {
  return config::to_uri(config.source);
}

capture::CaptureOptions capture_options(const config::Config& config) {
  capture::CaptureOptions options;
  const auto& camera = config.camera;
  options.camera.format = capture::parse_pixel_format(camera.format, "camera.format");
  options.camera.width_px = static_cast<std::uint32_t>(camera.width_px);
  options.camera.height_px = static_cast<std::uint32_t>(camera.height_px);
  options.camera.fps = camera.fps;
  if (camera.exposure_ms) options.camera.controls.exposure_s = *camera.exposure_ms * 1e-3;
  if (camera.gain) options.camera.controls.gain = *camera.gain;
  if (camera.white_balance_k) options.camera.controls.white_balance_k = *camera.white_balance_k;
  if (camera.focus) options.camera.controls.focus = *camera.focus;
  options.camera.controls.power_line_hz = camera.power_line_hz;
  if (config.source.kind == config::SourceConfig::Kind::sim) {
    options.simulation = simulation_params(config);
    options.pacing = to_capture_pacing(config.sim.speed);
  } else {
    options.pacing = to_capture_pacing(config.source.speed);
  }
  if (!config.source.faults.empty()) {
    // The loader rejects faults for a camera; --replay can still turn the source into one.
    if (config.source.kind == config::SourceConfig::Kind::v4l2) {
      throw InputError(
          "source.faults: faults are injected by the fake V4L2 device, so only into replay: and sim "
          "sources; remove the key for a camera");
    }
    try {
      options.faults = capture::parse_fault_plan(config.source.faults);
    } catch (const InputError& e) {
      throw InputError(std::string("source.faults: ") + e.what());
    }
  }
  return options;
}

core::readout::ReadoutConfig readout_config(const config::Config& config) {
  core::readout::ReadoutConfig r = config::readout_settings(config);  // the loader checked this mapping
  if (config.source.kind == config::SourceConfig::Kind::sim) {
    const sim::SceneParams scene = simulation_params(config).scene;
    r.scale = {scene.scale.zero_px, scene.scale.px_per_incr, scene.scale.sign};
    r.pointer_rows = {scene.pointer_top_px, scene.pointer_bottom_px};
    r.polarity = scene.polarity == sim::Polarity::bright_on_dark ? core::readout::Polarity::bright
                                                                 : core::readout::Polarity::dark;
  }
  core::readout::validate(r);
  return r;
}

void check_settings(const config::Config& config) {
  (void)capture_options(config);  // formats, controls, the drill's faults
  (void)readout_config(config);
  const double fps = config.source.kind == config::SourceConfig::Kind::sim ? config.sim.fps : config.camera.fps;
  for (const auto kind :
       {config::MeasurementKind::gyro, config::MeasurementKind::tape_zero, config::MeasurementKind::tracking}) {
    MeasurementSetup setup;
    setup.info.kind = kind;
    setup.model = config.fit.of(kind);
    setup.target_sigma_incr = config.fit.target_sigma_incr;
    setup.robust = config.fit.robust;
    (void)fit_config(setup, fps);
  }
  if (config.source.kind == config::SourceConfig::Kind::sim) {
    const sim::MeasurementSimulator simulation(simulation_params(config));  // checks the timing
  }
}

core::fit::FitConfig fit_config(const MeasurementSetup& setup, double frame_rate_hz) {
  core::fit::FitConfig f = core::fit::FitConfig::defaults_for(setup.info.kind);
  f.fit_drift = setup.model.drift;
  f.fit_overtone = setup.model.overtone;
  f.loss = setup.robust ? core::fit::RobustLoss::huber : core::fit::RobustLoss::none;
  if (setup.model.omega_rad_s)
    f.omega_prior_rad_s = core::fit::Prior{setup.model.omega_rad_s->value, setup.model.omega_rad_s->sigma};
  if (setup.model.damping_per_s) {
    f.damping_prior_per_s = core::fit::Prior{setup.model.damping_per_s->value, setup.model.damping_per_s->sigma};
  }
  f.target_mean_sigma_incr = setup.target_sigma_incr;
  if (frame_rate_hz > 0.0) f.expected_frame_rate_hz = frame_rate_hz;
  core::fit::validate(f);
  return f;
}

}  // namespace gyrod::daemon
