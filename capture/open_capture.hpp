#pragma once
// One factory from a source string to a running capture, so the daemon does not need to
// know the backend:
//   v4l2:/dev/video0, /dev/video0, /dev/v4l/by-id/...   a camera, through the kernel
//   v4l2:auto     the first camera (capture/first_camera.hpp), chosen when gyrod starts
//   replay:PATH   a native recording, an image-sequence directory (frames.csv), a
//                 v4l2-ctl --stream-to-hdr file or any video OpenCV reads, through
//                 the fake V4L2 device
//   sim           the simulator, live, through the fake V4L2 device
// Everything after the factory is the same code for all of them.

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "capture/camera_config.hpp"
#include "capture/capture.hpp"
#include "capture/fake_v4l2_device.hpp"
#include "capture/fault_plan.hpp"
#include "capture/frame_source.hpp"
#include "capture/pacing.hpp"
#include "sim/scene_params.hpp"

namespace gyrod::capture {

/// The path of a `v4l2:auto` source: resolved by open_capture, not by the parser.
inline constexpr std::string_view kFirstCamera = "auto";

struct SourceSpec {
  enum class Kind { v4l2, replay, sim };
  Kind kind = Kind::sim;
  std::string path;  ///< device path (v4l2) or file/directory (replay)
};

/// Throws InputError naming [source] and the accepted forms.
[[nodiscard]] SourceSpec parse_source(std::string_view text);

struct CaptureOptions {
  CameraConfig
      camera;     ///< a camera: everything; replay and sim: buffers and controls (format and size are the source's)
  Pacing pacing;  ///< replay and sim
  CaptureTuning tuning;
  std::optional<OverflowPolicy> overflow;  ///< default: block with `max` pacing, else drop_newest
  sim::SimulationParams simulation;        ///< sim
  FaultPlan faults;                        ///< replay and sim: faults the fake device injects
  std::vector<PixelFormat> fake_formats;   ///< replay and sim: also offer these (converted from GREY)
  FakeTimestamps fake_timestamps = FakeTimestamps::source;
  LogSink log;
  StateCallback on_state;
};

/// The frame source a replay:PATH names, chosen by content: GYRODREC magic, a directory
/// with frames.csv, a --stream-to-hdr file, else OpenCV videoio. InputError if none fits.
[[nodiscard]] std::unique_ptr<FrameSource> open_replay_source(const std::string& path, const CaptureOptions& options);

/// Parses `source`, builds the backend and starts the capture thread. Bad sources and
/// unreadable replays throw InputError at once; a camera that is not plugged in yet is
/// retried by the capture thread (state `opening`).
[[nodiscard]] std::unique_ptr<Capture> open_capture(std::string_view source, const CaptureOptions& options);

}  // namespace gyrod::capture
