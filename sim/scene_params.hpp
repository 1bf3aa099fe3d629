#pragma once
// Parameters of the simulated gyro display as the webcam sees it, and of a simulated
// measurement (signal, frame timing). Every field has a sane default: the "clean"
// scene of issue 3 (pointer sigma 1.2 px, 100 DN deep on a 200 DN ground, 2 DN read
// noise) with the paper's geometry (640x480, 15.625 px/incr, i.e. 1 px = 0.064 incr).

#include <cstdint>
#include <string_view>

#include "core/oscillation_model.hpp"

namespace gyrod::sim {

enum class Polarity {
  dark_on_bright,  ///< dark pointer line on a bright scale (the paper's display)
  bright_on_dark,  ///< bright light-mark on a dark scale
};

/// Linear scale: x_px = zero_px + sign * px_per_incr * u_incr (NOTES.md, section 3.1).
struct ScaleGeometry {
  double zero_px = 320.0;
  double px_per_incr = 15.625;
  int sign = +1;
};

struct SceneParams {
  int width_px = 640;
  int height_px = 480;
  ScaleGeometry scale;

  // Rows are half-open ranges [top, bottom) in image rows.
  int digit_top_px = 95;  ///< digits above every 5th tick
  int digit_height_px = 30;
  int long_tick_top_px = 135;   ///< every 5th tick starts here
  int short_tick_top_px = 165;  ///< the other ticks start here
  int tick_bottom_px = 215;
  int pointer_top_px = 240;     ///< the pointer line's rows
  int pointer_bottom_px = 330;  ///< 90 rows, as the paper's template

  double tick_sigma_px = 0.45;    ///< ticks are sharp lines (NOTES.md: they can fool a thin template)
  double tick_depth = 0.6;        ///< fraction of the ground the ticks take away
  double pointer_sigma_px = 1.2;  ///< Gaussian cross-profile of the pointer
  double pointer_depth = 0.5;     ///< fraction of the ground the pointer takes away at its centre
  bool digits = true;

  Polarity polarity = Polarity::dark_on_bright;
  double white_dn = 200.0;  ///< ground level (dark polarity) at full illumination
  double black_dn = 0.0;    ///< level of full coverage (dark polarity); the ground for bright polarity

  double vignetting = 0.25;       ///< relative illumination loss at the image corners
  double gradient = 0.08;         ///< relative illumination change from left to right edge
  double defocus_sigma_px = 0.0;  ///< extra Gaussian blur of everything on the display

  double read_noise_dn = 2.0;     ///< Gaussian read noise, DN
  double electrons_per_dn = 0.0;  ///< shot noise: conversion gain; 0 switches shot noise off

  double flicker_fraction = 0.0;  ///< relative brightness modulation per frame
  double flicker_hz = 0.9;        ///< its apparent frequency (mains light beating with the frame rate)
  int jpeg_quality = 0;           ///< in-memory JPEG round trip per frame; 0 = none

  double camera_step_px = 0.0;         ///< the display jumps by this many px (camera knocked) ...
  double camera_step_time_s = 0.0;     ///< ... at this time
  double camera_drift_px_per_s = 0.0;  ///< slow drift of the display in the image
};

struct TimingParams {
  double fps = 25.0;
  double duration_s = 900.0;
  double exposure_s = 0.02;
  double jitter_s = 0.0;           ///< sigma of irregular frame instants (clamped to 0.2 frame); timestamps stay true
  double timestamp_error_s = 0.0;  ///< sigma of the reported timestamps' error (clamped to 0.2 frame)
  double drop_probability = 0.0;   ///< probability that a frame is lost (sequence gap)
};

struct SimulationParams {
  core::OscillationModel signal = core::OscillationModel::paper_gyro();
  SceneParams scene;
  TimingParams timing;
  std::uint64_t seed = 1;
};

/// Named presets: "gyro" (Table 2 gyro set), "tape-zero" (Table 2 tape-zero set);
/// scene presets "clean" and "hard" (issue 3: ticks inside the pointer rows, JPEG
/// quality 75, 2 % flicker, pointer sigma 1.5 px, noise 3 DN).
void apply_signal_preset(SimulationParams& params, std::string_view name);
void apply_scene_preset(SceneParams& scene, std::string_view name);

}  // namespace gyrod::sim
