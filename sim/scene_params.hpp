#pragma once
// Parameters of the simulated gyro display as the webcam sees it, and of a simulated
// measurement (signal, frame timing). Every field has a sane default: the "clean"
// scene (pointer sigma 1.2 px, 100 DN deep on a 200 DN ground, 2 DN read
// noise) with the paper's geometry (640x480, 15.625 px/incr, i.e. 1 px = 0.064 incr).

#include <cstdint>
#include <string_view>

#include "core/oscillation_model.hpp"

namespace gyrod::sim {

enum class Polarity {
  dark_on_bright,  ///< dark pointer line on a bright scale (the paper's display)
  bright_on_dark,  ///< bright light-mark on a dark scale
};

/// Linear scale: x_px = zero_px + sign * px_per_incr * u_incr (NOTES.md, section 3.1), in
/// display coordinates (the image of an ideal camera that neither moves nor distorts).
struct ScaleGeometry {
  double zero_px = 320.0;
  double px_per_incr = 15.625;
  int sign = +1;
};

/// Printing error of the graduation: tick k is drawn at increment k + e_k, e_k uniform in
/// [-error_incr, +error_incr], a pure function of (seed, k) (sim/scene_geometry.hpp). The
/// truth stays the ideal scale: the pointer's reading u is where it stands on it.
struct Graduation {
  double error_incr = 0.0;  ///< 0: ticks exactly at every increment
  std::uint64_t seed = 1;
};

/// Radial lens distortion of the camera (Brown's model, two terms), fixed in the image.
/// The map goes from the ideal image point p (display coordinates after camera roll and
/// shift) to the distorted one: p_d = c + (p - c)(1 + k1 rho^2 + k2 rho^4) with
/// rho = |p - c| / (half the image diagonal), c = image centre + (centre_dx_px, centre_dy_px).
/// k1 < 0 is barrel distortion (points move towards c), k1 > 0 pincushion.
struct LensDistortion {
  double k1 = 0.0;
  double k2 = 0.0;
  double centre_dx_px = 0.0;  ///< centre of distortion relative to the image centre
  double centre_dy_px = 0.0;
};

/// The eyepiece's field stop as the camera sees it, fixed in the image: a circle of
/// radius_px about the image centre + (centre_dx_px, centre_dy_px), dark outside, with a
/// soft edge (the transmission falls as a Gaussian-blurred step of sigma edge_sigma_px) and
/// rim vignetting (the light inside falls by rim_vignetting * (r / radius_px)^2).
struct Eyepiece {
  double radius_px = 0.0;  ///< 0: no eyepiece circle
  double centre_dx_px = 0.0;
  double centre_dy_px = 0.0;
  double edge_sigma_px = 2.0;
  double rim_vignetting = 0.3;
};

enum class PointerKind {
  gaussian,  ///< Gaussian cross-profile of sigma pointer_sigma_px (the default)
  bar,       ///< flat bar bar_width_px wide (between its half-depth points), edges soft by bar_edge_sigma_px
  shadowed,  ///< asymmetric line (left flank pointer_sigma_px, right flank right_sigma_px) and a shadow beside it
};

/// The pointer's cross-profile beyond the default Gaussian. The pointer's position (the
/// truth) is the line's centre: the middle of the bar, the peak of the asymmetric line.
struct PointerShape {
  PointerKind kind = PointerKind::gaussian;
  double bar_width_px = 3.5;       ///< bar: full width between the half-depth points
  double bar_edge_sigma_px = 0.5;  ///< bar: Gaussian softness of its edges
  double right_sigma_px = 0.0;     ///< shadowed: sigma of the line's right flank (0: pointer_sigma_px)
  double shadow_depth = 0.15;      ///< shadowed: fraction of the ground the shadow takes away at its centre
  double shadow_offset_px = 2.5;   ///< shadowed: shadow centre minus line centre (+: to the right)
  double shadow_sigma_px = 2.0;    ///< shadowed: Gaussian sigma of the shadow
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
  PointerShape pointer_shape;
  Graduation graduation;
  bool digits = true;

  Polarity polarity = Polarity::dark_on_bright;
  double white_dn = 200.0;  ///< ground level (dark polarity) at full illumination
  double black_dn = 0.0;    ///< level of full coverage (dark polarity); the ground for bright polarity

  double vignetting = 0.25;       ///< relative illumination loss at the image corners
  double gradient = 0.08;         ///< relative illumination change from left to right edge
  double defocus_sigma_px = 0.0;  ///< extra Gaussian blur of everything on the display
  LensDistortion distortion;
  Eyepiece eyepiece;

  double read_noise_dn = 2.0;     ///< Gaussian read noise, DN
  double electrons_per_dn = 0.0;  ///< shot noise: conversion gain; 0 switches shot noise off

  double flicker_fraction = 0.0;  ///< relative brightness modulation per frame
  double flicker_hz = 0.9;        ///< its apparent frequency (mains light beating with the frame rate)
  int jpeg_quality = 0;           ///< in-memory JPEG round trip per frame; 0 = none

  // Camera motion moves the display (ticks, digits, pointer) under the camera's optics
  // (distortion, eyepiece circle, vignetting stay fixed in the image). The shift is
  // horizontal, in ideal image px: step + drift_rate * t + thermal_px * (1 - exp(-t / tau)).
  double camera_step_px = 0.0;           ///< the display jumps by this many px (camera knocked) ...
  double camera_step_time_s = 0.0;       ///< ... at this time
  double camera_drift_px_per_s = 0.0;    ///< slow drift of the display in the image
  double camera_thermal_drift_px = 0.0;  ///< exponential (thermal) drift: its final amplitude ...
  double camera_thermal_tau_s = 300.0;   ///< ... and time constant
  double camera_roll_rad = 0.0;          ///< rotation of the display about the image centre (+: clockwise on screen)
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
/// scene presets "clean" and "hard" (ticks inside the pointer rows, JPEG
/// quality 75, 2 % flicker, pointer sigma 1.5 px, noise 3 DN).
void apply_signal_preset(SimulationParams& params, std::string_view name);
void apply_scene_preset(SceneParams& scene, std::string_view name);

}  // namespace gyrod::sim
