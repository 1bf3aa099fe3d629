#pragma once
// Checks every frame's timestamp before the pipeline uses it, so that no timestamp a
// driver, a recording or a frames.csv holds can overflow a computation or warp the
// measurement's time. A timestamp must be a plausible time (|t| <= 2^53 us, ~285
// years: any difference of two is exact in int64 and in a double) and follow the
// previous frame's: at most `backward_tolerance_us` earlier, at most `max_step_us`
// later (after a reopen of the device, up to `max_gap_us`: the outage is real time).
//
// A frame that breaks this is a jump: an event (the caller logs and counts it) and a
// gap (the frame is dropped and counts as lost), never a time the fit sees. What the
// next frame does decides what the jump was: if it continues the old timeline, the
// jump was one bad frame; if it continues the jumped one, the clock really moved. A
// step forward then is time that passed (kept); a step back, or forward by more than
// `max_gap_us`, is a clock that stepped: the timeline is re-anchored so the dropped
// frame's slot lies one frame interval after the last good frame, and the
// measurement's time runs on without a step.

#include <cstdint>
#include <optional>

namespace gyrod::capture {

inline constexpr std::int64_t kMaxTimestampUs = std::int64_t{1} << 53;

struct TimestampGuardSettings {
  std::int64_t backward_tolerance_us = 20'000;              ///< jitter of a driver's clock recovery
  std::int64_t max_step_us = 10'000'000;                    ///< within a session (the stall timeout reopens sooner)
  std::int64_t max_gap_us = std::int64_t{86400} * 1000000;  ///< across a reopen: any real outage of a measurement
};

class TimestampGuard {
 public:
  explicit TimestampGuard(TimestampGuardSettings settings = {}) : settings_(settings) {}

  struct Step {
    enum class Kind { ok, invalid, jump };
    Kind kind = Kind::ok;
    std::int64_t t_us = 0;  ///< ok: the time to use; otherwise the time the dropped frame's slot had
    double jump_s = 0.0;    ///< jump: how far the raw timestamp jumped
  };

  /// The next frame's raw timestamp; `valid` false: the driver's did not even convert.
  Step next(std::int64_t raw_us, bool valid = true);
  /// The device was (re)opened: the next frame may follow after a long outage.
  void new_session() { session_start_ = true; }

 private:
  Step accept(std::int64_t raw_us);

  TimestampGuardSettings settings_;
  std::optional<std::int64_t> last_raw_us_;  ///< raw time of the last accepted frame
  std::int64_t offset_us_ = 0;               ///< added to raw times after a re-anchoring
  std::int64_t interval_us_ = 0;             ///< smoothed time between accepted frames
  bool session_start_ = true;
  std::optional<std::int64_t> jumped_raw_us_;  ///< the dropped frame of a jump not yet decided
  std::int64_t jumped_by_us_ = 0;
};

}  // namespace gyrod::capture
