#include "capture/sequence_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace gyrod::capture {

SequenceTracker::Step SequenceTracker::next(std::uint32_t device_sequence, double timestamp_s, bool same_clock) {
  Step step;
  if (first_) {
    step.sequence = keep_numbering_ ? static_cast<std::int64_t>(device_sequence) : 0;
    first_sequence_ = step.sequence;
  } else if (session_start_) {
    // A new session: how many frame slots fit between the last frame and this one?
    std::int64_t advance = 1;
    const double dt = timestamp_s - last_t_s_;
    if (same_clock && interval_s_ > 0.0 && dt > 0.0) {
      advance = std::max<std::int64_t>(1, std::llround(dt / interval_s_));
    }
    step.sequence = last_ + advance;
    step.missing = advance - 1;
  } else {
    const std::uint32_t delta = device_sequence - last_device_;  // modulo 2^32
    if (delta == 0 || delta > (1U << 30)) {
      step.anomaly = true;
      step.sequence = last_ + 1;
    } else {
      step.sequence = last_ + delta;
      step.missing = static_cast<std::int64_t>(delta) - 1;
      const double dt = timestamp_s - last_t_s_;
      if (same_clock && dt > 0.0) {
        const double per_frame = dt / delta;
        interval_s_ = interval_s_ > 0.0 ? 0.9 * interval_s_ + 0.1 * per_frame : per_frame;
      }
    }
  }
  first_ = false;
  session_start_ = false;
  last_device_ = device_sequence;
  last_ = step.sequence;
  last_t_s_ = timestamp_s;
  return step;
}

}  // namespace gyrod::capture
