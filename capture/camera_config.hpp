#pragma once
// What the capture asks of a camera: format, size, frame rate, buffers and the
// controls that must not drift during a measurement ([camera] in the daemon's config).

#include <cstdint>
#include <optional>

#include "capture/pixel_format.hpp"

namespace gyrod::capture {

/// Manual values for the controls that would ruin a measurement if left automatic.
/// Auto exposure, exposure priority (dynamic frame rate), auto gain, auto white balance
/// and autofocus are always switched off; an absent value keeps the camera's current
/// manual value.
struct ControlSettings {
  std::optional<double> exposure_s;             ///< V4L2 exposure_time_absolute (100 us units)
  std::optional<std::int32_t> gain;             ///< camera units
  std::optional<std::int32_t> white_balance_k;  ///< white_balance_temperature
  std::optional<std::int32_t> focus;            ///< focus_absolute, camera units
  std::optional<int> power_line_hz;             ///< 0 (off), 50 or 60: anti-flicker
};

struct CameraConfig {
  std::optional<PixelFormat> format;  ///< nullopt: the first of GREY, YUYV, MJPEG the camera offers
  std::uint32_t width_px = 0;         ///< 0 with height 0: the driver's current size
  std::uint32_t height_px = 0;
  double fps = 0.0;                ///< 0: the driver's current rate
  std::uint32_t buffer_count = 6;  ///< mmap buffers requested (the driver may grant more or fewer)
  ControlSettings controls;
};

/// Throws InputError naming the [camera] key and the accepted range.
void validate(const CameraConfig& config);

}  // namespace gyrod::capture
