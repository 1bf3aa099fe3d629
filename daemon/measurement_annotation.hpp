#pragma once
// The one way a measurement's metadata changes (START, STOP, ANNOTATE, READING, and a
// journal read back): corrections of alpha_s, z, w1k replace the old values, notes and
// circle readings are appended, never replaced, and the readings fit (w1k and the
// tracking mean N, core/fit/readings_fit.hpp) is derived again from all the readings.
// The processing thread applies it to the running measurement, the socket thread to its
// mirror of the results: the same readings give the same fit on both.

#include <optional>
#include <string>

#include "daemon/records.hpp"

namespace gyrod::daemon {

/// At most this many notes and circle readings per measurement (a result stays small).
inline constexpr std::size_t kMaxNotes = 64;
inline constexpr std::size_t kMaxReadings = 2000;

/// Merges `delta` into `info` and refreshes the readings fit.
void annotate(MeasurementInfo& info, const MeasurementMetadata& delta);

/// The fit of `info`'s readings; nullopt without readings.
[[nodiscard]] std::optional<ReadingsFitFields> readings_fit_of(const MeasurementInfo& info);

/// Why `delta` cannot be applied to `info` (too many notes or readings, a reading at the
/// time of one already there, readings for a measurement that is not tracking), or "".
[[nodiscard]] std::string annotation_problem(const MeasurementInfo& info, const MeasurementMetadata& delta);

}  // namespace gyrod::daemon
