#pragma once
// Runs of frames the robust loss rejects (docs/fitter.md, "Checks"). A misread or a
// bump is rejected and forgotten; a camera knocked on the display (or a pointer read off
// the scale) makes the robust loss reject every later frame, and the fit would freeze
// in silence. This watches the arrivals: a cluster of rejections begins with a rejected
// frame after at least `run_s` of frames that fit, and it becomes a run once it has
// lasted `run_s` with at least 10 rejected frames making up `enter_fraction` of its
// frames (a ringing bump lets a frame through now and then, a misread every few seconds
// never makes a run). A run ends when frames have fitted again in a row for `run_s` and
// the share of rejected frames in the recent window is below half of `enter_fraction`.
// Reads the arrival marks of the sample store; O(1) per sample (amortised), no memory.

#include <cstdint>

#include "core/fit/sample_store.hpp"

namespace gyrod::core::fit {

class RejectionRuns {
 public:
  enum class Change { none, started, ended };

  void configure(double window_s, double run_s, double enter_fraction);
  void reset();

  /// Sample `i` (the newest of `store`) arrived; `judged`: the fit is determined, so a
  /// rejection means something (before that, no run starts). Returns what changed.
  Change add(const SampleStore& store, std::int64_t i, bool judged);

  [[nodiscard]] bool active() const { return active_; }
  /// Share of the window's frames rejected on arrival; 0 with an empty window.
  [[nodiscard]] double fraction() const;
  [[nodiscard]] std::int64_t window_frames() const { return window_frames_; }
  /// The running (or just ended) run: its first rejected frame's time, frames rejected in it.
  [[nodiscard]] double run_start_s() const { return run_start_s_; }
  [[nodiscard]] double run_last_rejected_s() const { return last_rejected_s_; }
  [[nodiscard]] std::int64_t run_frames() const { return run_frames_; }

 private:
  static constexpr std::int64_t kMinRunFrames = 10;

  double window_s_ = 10.0;
  double run_s_ = 2.0;
  double enter_fraction_ = 0.5;

  std::int64_t window_start_ = 0;  ///< index of the oldest sample in the window
  std::int64_t window_frames_ = 0;
  std::int64_t window_rejected_ = 0;
  bool in_cluster_ = false;
  double cluster_start_s_ = 0.0;
  std::int64_t cluster_frames_ = 0;
  std::int64_t cluster_rejected_ = 0;
  std::int64_t accepted_streak_ = 0;
  double accepted_streak_start_s_ = 0.0;
  bool active_ = false;
  double run_start_s_ = 0.0;
  double last_rejected_s_ = 0.0;
  std::int64_t run_frames_ = 0;
};

}  // namespace gyrod::core::fit
