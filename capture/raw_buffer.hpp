#pragma once
// A captured buffer exactly as the driver delivered it, plus the sequence number and
// timestamp the pipeline assigned: what a native recording stores.

#include <cstdint>
#include <span>

#include "capture/pixel_format.hpp"
#include "capture/timestamp_source.hpp"

namespace gyrod::capture {

struct RawBuffer {
  FrameFormat format;
  std::span<const std::uint8_t> bytes;    ///< bytesused bytes of the mmap buffer
  std::uint32_t flags = 0;                ///< v4l2_buffer.flags
  std::uint32_t device_sequence = 0;      ///< v4l2_buffer.sequence
  std::int64_t driver_timestamp_sec = 0;  ///< v4l2_buffer.timestamp
  std::int64_t driver_timestamp_usec = 0;
  std::int64_t sequence = 0;      ///< rebased: 0 for the first frame of the capture
  std::int64_t timestamp_us = 0;  ///< the time the pipeline uses (the driver's, or the dequeue time if it had none)
  TimestampSource timestamp_source = TimestampSource::unknown;  ///< what timestamp_us marks
};

}  // namespace gyrod::capture
