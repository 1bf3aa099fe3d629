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
  in_cluster_ = false;
  cluster_frames_ = 0;
  cluster_rejected_ = 0;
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
  const bool long_clean = accepted_streak_ >= kMinRunFrames && t - accepted_streak_start_s_ >= run_s_;
  if (rejected) {
    if (!in_cluster_ || long_clean) {  // a new cluster of rejections
      in_cluster_ = true;
      cluster_start_s_ = t;
      cluster_frames_ = 0;
      cluster_rejected_ = 0;
    }
    ++cluster_rejected_;
    accepted_streak_ = 0;
    last_rejected_s_ = t;
  } else if (accepted_streak_++ == 0) {
    accepted_streak_start_s_ = t;
  }
  if (in_cluster_) ++cluster_frames_;
  if (!active_) {
    if (!judged || !in_cluster_) return Change::none;
    const bool run = t - cluster_start_s_ >= run_s_ && cluster_rejected_ >= kMinRunFrames &&
                     static_cast<double>(cluster_rejected_) >= enter_fraction_ * static_cast<double>(cluster_frames_);
    if (!run) return Change::none;
    active_ = true;
    run_start_s_ = cluster_start_s_;
    run_frames_ = cluster_rejected_;
    return Change::started;
  }
  if (rejected) ++run_frames_;
  const bool fitting_again =
      accepted_streak_ >= kMinRunFrames && t - accepted_streak_start_s_ >= run_s_ && fraction() < 0.5 * enter_fraction_;
  if (!fitting_again) return Change::none;
  active_ = false;
  in_cluster_ = false;
  return Change::ended;
}

}  // namespace gyrod::core::fit
