#pragma once
// Faults a fake V4L2 device injects, each at a frame of its source (0-based, counted in
// the order the source yields frames, dropped ones included), so tests are repeatable.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace gyrod::capture {

enum class FaultKind {
  unplug,           ///< before frame N: the device disappears (ENODEV, POLLERR|POLLHUP); back after `seconds`
  io_error,         ///< before frame N: the queue fails (poll POLLERR, DQBUF/QBUF EIO) until STREAMOFF
  stall,            ///< before frame N: no frames for `seconds` (poll times out)
  sequence_gap,     ///< frames N .. N+count-1 are dropped silently (Debian 12 uvcvideo on a corrupt frame)
  error_flag,       ///< frame N is delivered with V4L2_BUF_FLAG_ERROR (and half its payload)
  corrupt_mjpeg,    ///< frame N's entropy-coded data is cut short; SOI and EOI stay (MJPEG only)
  truncated_mjpeg,  ///< frame N loses its second half, EOI included (MJPEG only)
  tiny_buffer,      ///< frame N has bytesused = 16
  empty_buffer,     ///< frame N has bytesused = 0
  stray_index,      ///< DQBUF before frame N returns a buffer index that was never queued
};

struct Fault {
  FaultKind kind = FaultKind::stall;
  std::int64_t frame = 0;
  double seconds = 0.0;    ///< unplug: until replug (0: until replug() is called); stall: length
  std::int64_t count = 1;  ///< sequence_gap: frames dropped
};

using FaultPlan = std::vector<Fault>;

/// Parses "kind@frame[:value],...", e.g. "unplug@100:0.5,stall@200:0.3,gap@300:5,error@50".
/// Kinds: unplug, eio, stall, gap, error, corrupt, truncated, tiny, empty, stray.
/// Throws InputError naming the bad item.
[[nodiscard]] FaultPlan parse_fault_plan(std::string_view text);

[[nodiscard]] std::string_view to_string(FaultKind kind);

}  // namespace gyrod::capture
