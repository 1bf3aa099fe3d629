#pragma once
// What the capture reports to the daemon: its state (for status and LEDs) and its
// counters.

#include <cstdint>
#include <functional>
#include <string_view>

namespace gyrod::capture {

enum class CaptureState {
  opening,      ///< first attempt to open and configure the device (retried while it is absent)
  streaming,    ///< frames arrive
  stalled,      ///< streaming, but no frame for CaptureTuning::stall_timeout_s
  device_lost,  ///< unplugged or failed (ENODEV, EIO, POLLERR/POLLHUP); waiting to reopen
  reopening,    ///< trying to open and configure it again (with backoff)
  ended,        ///< a replay or the simulator has no more frames
  stopped,      ///< stop() was called
  failed,       ///< the device cannot do what [camera] asks (InputError); no retry
};

[[nodiscard]] std::string_view to_string(CaptureState state);

/// Called on the capture thread on every state change; must be thread-safe and quick.
using StateCallback = std::function<void(CaptureState state, std::string_view reason)>;

struct CaptureCounters {
  std::int64_t delivered = 0;        ///< frames handed to processing
  std::int64_t lost = 0;             ///< frames that never reached processing: the five below
  std::int64_t sequence_gaps = 0;    ///< missing in the driver's numbering (estimated across a reopen)
  std::int64_t errors = 0;           ///< buffers flagged V4L2_BUF_FLAG_ERROR
  std::int64_t corrupt = 0;          ///< wrong size, no SOI/EOI, undecodable
  std::int64_t queue_drops = 0;      ///< dropped because processing fell behind
  std::int64_t timestamp_jumps = 0;  ///< dropped because their timestamp was impossible or jumped
  std::int64_t stray_buffers = 0;    ///< buffers the driver returned that were never queued (ignored)
  std::int64_t stalls = 0;
  std::int64_t device_losses = 0;
  std::int64_t reopens = 0;  ///< successful reopens after a loss
};

}  // namespace gyrod::capture
