#include "capture/timestamp_source.hpp"

namespace gyrod::capture {

static_assert((kTstampSrcMidExposure & ~V4L2_BUF_FLAG_TSTAMP_SRC_MASK) == 0);
static_assert((kTstampSrcDequeueTime & ~V4L2_BUF_FLAG_TSTAMP_SRC_MASK) == 0);
static_assert((kTstampSrcUnknown & ~V4L2_BUF_FLAG_TSTAMP_SRC_MASK) == 0);

TimestampSource timestamp_source(std::uint32_t flags) {
  if ((flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) != V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) return TimestampSource::dequeue_time;
  switch (flags & V4L2_BUF_FLAG_TSTAMP_SRC_MASK) {
    case V4L2_BUF_FLAG_TSTAMP_SRC_SOE:
      return TimestampSource::start_of_exposure;
    case V4L2_BUF_FLAG_TSTAMP_SRC_EOF:
      return TimestampSource::end_of_frame;
    case kTstampSrcMidExposure:
      return TimestampSource::mid_exposure;
    case kTstampSrcDequeueTime:
      return TimestampSource::dequeue_time;
    default:
      return TimestampSource::unknown;
  }
}

std::uint32_t timestamp_flags(TimestampSource source) {
  std::uint32_t src = V4L2_BUF_FLAG_TSTAMP_SRC_EOF;
  switch (source) {
    case TimestampSource::start_of_exposure:
      src = V4L2_BUF_FLAG_TSTAMP_SRC_SOE;
      break;
    case TimestampSource::mid_exposure:
      src = kTstampSrcMidExposure;
      break;
    case TimestampSource::dequeue_time:
      src = kTstampSrcDequeueTime;
      break;
    case TimestampSource::unknown:
      src = kTstampSrcUnknown;
      break;
    case TimestampSource::end_of_frame:
      break;
  }
  return V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | src;
}

std::string_view to_string(TimestampSource source) {
  switch (source) {
    case TimestampSource::start_of_exposure:
      return "start_of_exposure";
    case TimestampSource::end_of_frame:
      return "end_of_frame";
    case TimestampSource::mid_exposure:
      return "mid_exposure";
    case TimestampSource::dequeue_time:
      return "dequeue_time";
    case TimestampSource::unknown:
      break;
  }
  return "unknown";
}

}  // namespace gyrod::capture
