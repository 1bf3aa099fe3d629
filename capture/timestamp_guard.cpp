#include "capture/timestamp_guard.hpp"

namespace gyrod::capture {

namespace {
constexpr std::int64_t kMaxOutputUs = std::int64_t{1} << 60;  // re-anchored times stay far from overflow
}

TimestampGuard::Step TimestampGuard::accept(std::int64_t raw_us) {
  if (last_raw_us_) {
    const std::int64_t dt = raw_us - *last_raw_us_;
    if (dt > 0 && (interval_us_ == 0 || dt < 4 * interval_us_)) {  // an outage is not a frame interval
      interval_us_ = interval_us_ == 0 ? dt : (9 * interval_us_ + dt) / 10;
    }
  }
  if (raw_us + offset_us_ > kMaxOutputUs || raw_us + offset_us_ < -kMaxOutputUs) offset_us_ = 0;
  last_raw_us_ = raw_us;
  jumped_raw_us_.reset();
  session_start_ = false;
  Step step;
  step.t_us = raw_us + offset_us_;
  return step;
}

TimestampGuard::Step TimestampGuard::next(std::int64_t raw_us, bool valid) {
  Step step;
  step.t_us = last_raw_us_ ? *last_raw_us_ + offset_us_ + interval_us_ : 0;  // the slot, if dropped
  if (!valid || raw_us < -kMaxTimestampUs || raw_us > kMaxTimestampUs) {
    step.kind = Step::Kind::invalid;
    return step;
  }
  if (!last_raw_us_) return accept(raw_us);
  const std::int64_t dt = raw_us - *last_raw_us_;  // both within +-2^53: no overflow
  const std::int64_t forward_limit = session_start_ ? settings_.max_gap_us : settings_.max_step_us;
  if (dt >= -settings_.backward_tolerance_us && dt <= forward_limit) return accept(raw_us);
  if (jumped_raw_us_) {
    const std::int64_t since_jumped = raw_us - *jumped_raw_us_;
    if (since_jumped >= -settings_.backward_tolerance_us && since_jumped <= settings_.max_step_us) {
      // This frame continues the jumped one's timeline: the clock really moved.
      if (jumped_by_us_ < 0 || jumped_by_us_ > settings_.max_gap_us) {
        const std::int64_t slot_of_jumped = *last_raw_us_ + offset_us_ + interval_us_;
        offset_us_ = slot_of_jumped - *jumped_raw_us_;  // a stepped clock: no step in the measurement's time
      }
      return accept(raw_us);
    }
  }
  step.kind = Step::Kind::jump;
  step.jump_s = static_cast<double>(dt) * 1e-6;
  jumped_raw_us_ = raw_us;
  jumped_by_us_ = dt;
  return step;
}

}  // namespace gyrod::capture
