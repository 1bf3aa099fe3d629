#pragma once
// The seam between the daemon and the measurement pipeline (capture -> frame queue ->
// readout -> fitter). The daemon owns the threads around it, the measurement
// lifecycle, the publishers, the journal, the LEDs and systemd; a Pipeline owns the
// source (V4L2, replay through the fake device, the simulator), the capture thread,
// the readout and the fitter, and turns each frame into a FrameRecord.
//
// Threads: start() and stop() are called on the main thread (start before, stop after
// the processing loop); next(), begin_measurement() and end_measurement() on the
// processing thread only. next() must return within its timeout even when no frame
// comes (camera unplugged), so the daemon can take commands and prove it is alive.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "config/config.hpp"
#include "daemon/daemon_stats.hpp"
#include "daemon/frame_tap.hpp"
#include "daemon/records.hpp"

namespace gyrod::daemon {

/// Liveness counters the watchdog reads (docs/protocol.md has nothing to do with it;
/// systemd/gyrod.service's WatchdogSec= does). The capture thread bumps `capture` once
/// per loop iteration (a frame, a poll timeout, a reopen attempt: alive but waiting for
/// a camera still counts); the daemon bumps `processing` once per next() call. The
/// watchdog is fed only while both move, so a wedged thread gets gyrod restarted.
struct Heartbeat {
  std::atomic<std::uint64_t> capture{0};
  std::atomic<std::uint64_t> processing{0};
};

/// What the fitter needs to know about a new measurement.
struct MeasurementSetup {
  MeasurementInfo info;
  config::FitKindConfig model;  ///< model options and priors of this kind ([fit.<kind>])
  double target_sigma_incr = 0.001;
  bool robust = true;
};

/// One processed frame.
struct PipelineFrame {
  /// seq, t_s (since the measurement's first frame; empty when no measurement runs),
  /// position_incr/position_px or reason, fit. `measurement` and `frames_lost` are
  /// the daemon's to fill.
  FrameRecord record;
  std::int64_t source_frames_lost = 0;  ///< lost by the source since start(): gaps, error buffers, queue drops
  /// Set on the frame at which the fit has something to say once (a run of rejected
  /// frames, the state turning suspect); `measurement` is the daemon's to fill.
  std::optional<FitEventRecord> fit_event;
};

enum class StepResult {
  frame,          ///< `out` holds a processed frame
  timeout,        ///< nothing within the timeout (source_state() says whether the camera is gone)
  end_of_stream,  ///< a replay or the simulation ended; no more frames will come
};

class Pipeline {
 public:
  virtual ~Pipeline() = default;

  /// Opens the source and starts capturing. Throws InputError (bad source: name it and
  /// the fix) or SystemError (a failed call). `heartbeat` outlives the pipeline.
  virtual void start(Heartbeat& heartbeat) = 0;
  /// Waits at most `timeout` for the next frame and processes it. Expected per-frame
  /// outcomes (no pointer, a corrupt buffer) are values in `out`; an exception means the
  /// pipeline cannot go on (the daemon logs it, lights the fault LED and exits non-zero).
  virtual StepResult next(std::chrono::milliseconds timeout, PipelineFrame& out) = 0;
  /// Resets the fitter for a new measurement; the next frame is its first (t = 0).
  virtual void begin_measurement(const MeasurementSetup& setup) = 0;
  /// Ends the running measurement; returns the final fit (it may refit in batch).
  virtual FitFields end_measurement() = 0;
  /// The source's state now (streaming, waiting for an unplugged camera, ended, ...).
  [[nodiscard]] virtual SourceState source_state() const = 0;
  /// The source for STATUS and the log, e.g. "v4l2:/dev/video0 640x480 MJPG 25 fps".
  [[nodiscard]] virtual std::string describe_source() const = 0;
  /// Stops capturing and joins the pipeline's threads.
  virtual void stop() = 0;
  /// Processing has finished (shutdown): what the source still delivers until stop() is
  /// discarded on purpose, not counted as lost.
  virtual void processing_finished() {}

  /// Hands every frame's raw buffer to `tap` in next(), before the buffer goes back
  /// (recordings, snapshots); nullptr: none. False if this pipeline has no raw frames.
  /// Called on the main thread while the processing thread is not running.
  virtual bool set_frame_tap(FrameTap* tap) { return tap == nullptr; }
  /// The source's camera, format and controls as JSON (a recording's header). Any thread.
  [[nodiscard]] virtual nlohmann::json capture_metadata() const { return nlohmann::json::object(); }
  /// Frames lost by the source so far, also those no later frame has shown yet (a
  /// corrupt last frame, or a stream whose every frame was corrupt); empty if this
  /// pipeline only knows it from its frames (PipelineFrame::source_frames_lost).
  /// Processing thread.
  [[nodiscard]] virtual std::optional<std::int64_t> source_frames_lost() const { return std::nullopt; }
};

/// Makes the pipeline for a configuration. Throws InputError/SystemError as start() does.
using PipelineFactory = std::function<std::unique_ptr<Pipeline>(const config::Config&)>;

}  // namespace gyrod::daemon
