#pragma once
// Turns the driver's sequence numbers into the pipeline's: rebased so the first frame
// of a capture is 0, gaps counted as lost frames (uvcvideo on Debian 12 drops corrupt
// frames silently), 32-bit wrap-around handled. After a reopen the driver starts
// counting anew, so the outage is bridged by the timestamps and the measured frame
// interval; that estimate is counted as lost too.

#include <cstdint>

namespace gyrod::capture {

class SequenceTracker {
 public:
  /// `keep_numbering`: the first frame keeps its device number instead of 0 (a replay
  /// keeps its recording's numbers, so it reproduces the live result).
  explicit SequenceTracker(bool keep_numbering = false) : keep_numbering_(keep_numbering) {}

  struct Step {
    std::int64_t sequence = 0;  ///< rebased
    std::int64_t missing = 0;   ///< frames lost since the previous one
    bool anomaly = false;       ///< the driver repeated or went back: treated as the next frame
  };

  /// The next frame is the first after (re)opening the device.
  void new_session() { session_start_ = true; }

  /// `same_clock`: the timestamp comes from the same clock as the previous frame's.
  Step next(std::uint32_t device_sequence, double timestamp_s, bool same_clock);

  [[nodiscard]] double frame_interval_s() const { return interval_s_; }
  /// The first frame's number: 0, or its device number with keep_numbering.
  [[nodiscard]] std::int64_t first_sequence() const { return first_sequence_; }

 private:
  bool keep_numbering_ = false;
  std::int64_t first_sequence_ = 0;
  bool first_ = true;
  bool session_start_ = true;
  std::uint32_t last_device_ = 0;
  std::int64_t last_ = -1;
  double last_t_s_ = 0.0;
  double interval_s_ = 0.0;  // smoothed time per sequence step
};

}  // namespace gyrod::capture
