#pragma once
// Where a fake V4L2 device gets its frames: a native recording, an image-sequence
// directory, a video file, the simulator. The device asks for one frame at a time from
// its driver thread; every source has one fixed format for its whole length.

#include <cstdint>
#include <string>
#include <vector>

#include "capture/pixel_format.hpp"

namespace gyrod::capture {

struct SourceFrame {
  std::vector<std::uint8_t> bytes;  ///< payload in the source's format (reused from frame to frame)
  std::int64_t sequence = 0;        ///< the source's frame number: a gap is a frame the source itself lost
  std::int64_t timestamp_us = 0;    ///< the frame's own time, microseconds
  std::uint32_t timestamp_flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_SOE;
};

class FrameSource {
 public:
  FrameSource() = default;
  FrameSource(const FrameSource&) = delete;
  FrameSource& operator=(const FrameSource&) = delete;
  virtual ~FrameSource() = default;

  [[nodiscard]] virtual FrameFormat format() const = 0;
  [[nodiscard]] virtual double nominal_fps() const = 0;
  /// The next frame; false at the end. A frame the source cannot read is skipped (and
  /// shows as a sequence gap); errors that end the source throw.
  virtual bool next(SourceFrame& frame) = 0;
  [[nodiscard]] virtual std::string describe() const = 0;
};

}  // namespace gyrod::capture
