#pragma once
// An observer of every frame the pipeline processes, called on the processing thread
// while the buffer still belongs to the pipeline (before it goes back to the driver).
// The recorder (daemon/frame_recorder.hpp) is one: it copies what it needs and returns.
// Implementations must not block, allocate or take a lock shared with another thread.

#include "capture/raw_buffer.hpp"

namespace gyrod::daemon {

class FrameTap {
 public:
  virtual ~FrameTap() = default;
  /// Processing thread, once per frame. `raw.bytes` is valid only during the call.
  virtual void on_frame(const capture::RawBuffer& raw) = 0;
};

}  // namespace gyrod::daemon
