#pragma once
// What a buffer's timestamp marks, from its V4L2 flags. The kernel knows two points,
// start of exposure (TSTAMP_SRC_SOE) and end of frame (TSTAMP_SRC_EOF, the value 0);
// replays also carry mid-exposure times, nominal times (index / fps) (the simulator's and image sequences'
// convention) and a recording's dequeue times. The fake V4L2 device says so with three
// values of TSTAMP_SRC_MASK the kernel leaves unused (gyrod's only, never from a driver),
// so the flags always say what the timestamp is. A consumer that needs mid-exposure
// shifts by half the exposure time when the source is start_of_exposure.

#include <cstdint>
#include <string_view>

#include <linux/videodev2.h>

namespace gyrod::capture {

enum class TimestampSource : std::uint8_t {
  unknown,            ///< nothing seen yet, or a TSTAMP_SRC value no one defined
  start_of_exposure,  ///< V4L2_BUF_FLAG_TSTAMP_SRC_SOE (uvcvideo)
  end_of_frame,       ///< V4L2_BUF_FLAG_TSTAMP_SRC_EOF: when the last byte arrived
  mid_exposure,       ///< replays of image sequences, the simulator, video files
  dequeue_time,       ///< the driver's clock is not MONOTONIC: the capture's dequeue time
};

/// The fake device's TSTAMP_SRC values for replays (inside V4L2_BUF_FLAG_TSTAMP_SRC_MASK).
inline constexpr std::uint32_t kTstampSrcMidExposure = 0x00020000;
inline constexpr std::uint32_t kTstampSrcDequeueTime = 0x00030000;
inline constexpr std::uint32_t kTstampSrcUnknown = 0x00070000;  ///< nominal times (frame index / fps)

/// From v4l2_buffer.flags: dequeue_time unless the timestamp is MONOTONIC.
[[nodiscard]] TimestampSource timestamp_source(std::uint32_t flags);

/// The flags that say `source` on a MONOTONIC timestamp (the fake device, replays).
[[nodiscard]] std::uint32_t timestamp_flags(TimestampSource source);

/// "start_of_exposure", "end_of_frame", "mid_exposure", "dequeue_time", "unknown".
[[nodiscard]] std::string_view to_string(TimestampSource source);

}  // namespace gyrod::capture
