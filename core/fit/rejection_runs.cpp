#include "core/fit/rejection_runs.hpp"

namespace gyrod::core::fit {

void RejectionRuns::configure(double window_s, double run_s, double enter_fraction) {
  window_s_ = window_s;
  run_s_ = run_s;
  enter_fraction_ = enter_fraction;
  reset();
}

void RejectionRuns::reset() {
  window_start_ = 0;
  window_frames_ = 0;
  window_rejected_ = 0;
  rejected_streak_ = 0;
  accepted_streak_ = 0;
  active_ = false;
  run_frames_ = 0;
}

double RejectionRuns::fraction() const {
  return window_frames_ > 0 ? static_cast<double>(window_rejected_) / static_cast<double>(window_frames_) : 0.0;
}

RejectionRuns::Change RejectionRuns::add(const SampleStore& store, std::int64_t i, bool judged) {
  const double t = store.t(i);
  const bool rejected = store.rejected_on_arrival(i);
  ++window_frames_;
  if (rejected) ++window_rejected_;
  while (window_start_ < i && store.t(window_start_) < t - window_s_) {
    if (store.rejected_on_arrival(window_start_)) --window_rejected_;
    --window_frames_;
    ++window_start_;
  }
  if (rejected) {
    if (rejected_streak_++ == 0) rejected_streak_start_s_ = t;
    accepted_streak_ = 0;
    last_rejected_s_ = t;
  } else {
    if (accepted_streak_++ == 0) accepted_streak_start_s_ = t;
    rejected_streak_ = 0;
  }
  if (!active_) {
    if (!judged) return Change::none;
    const bool streak = rejected_streak_ >= kMinRunFrames && t - rejected_streak_start_s_ >= run_s_;
    const bool share = window_frames_ >= kMinWindowFrames && fraction() >= enter_fraction_;
    if (!streak && !share) return Change::none;
    active_ = true;
    run_start_s_ = streak ? rejected_streak_start_s_ : store.t(window_start_);
    run_frames_ = streak ? rejected_streak_ : window_rejected_;
    return Change::started;
  }
  if (rejected) ++run_frames_;
  const bool fitting_again =
      accepted_streak_ >= kMinRunFrames && t - accepted_streak_start_s_ >= run_s_ && fraction() < 0.5 * enter_fraction_;
  if (!fitting_again) return Change::none;
  active_ = false;
  return Change::ended;
}

}  // namespace gyrod::core::fit
