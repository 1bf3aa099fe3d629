#pragma once
// How fast a fake device delivers a recording: real time by the frames' own
// timestamps, a speed factor, or `max` (as fast as the consumer returns buffers, so
// no frame is ever dropped).

#include <string>
#include <string_view>

namespace gyrod::capture {

struct Pacing {
  enum class Mode { timestamps, max };
  Mode mode = Mode::timestamps;
  double speed = 1.0;  ///< timestamps mode: recording seconds per wall-clock second

  /// "max", "realtime" or a positive factor ("4", "0.5"). Throws InputError for --speed.
  static Pacing parse(std::string_view text);
  static Pacing realtime() { return {}; }
  static Pacing as_fast_as_possible() { return {Mode::max, 1.0}; }

  [[nodiscard]] std::string describe() const;
};

}  // namespace gyrod::capture
