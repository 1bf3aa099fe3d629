#pragma once
// The wrong kind: a tape swing (~84 s) measured as "gyro" (~453 s),
// or a free gyro swing measured as "tracking", stays "acquiring" for the measured kind
// however long it runs. This says which kind the data look like, so that the state's
// reason can tell the surveyor, e.g. "period 84 s: this looks like a tape-zero swing".
//
// Two sources of the data's period: the fit's own (when it found a period outside the
// measured kind's range), and, when the fit finds none, the linear prediction (44)-(47)
// on the bin means with the lag of each other kind's nominal period. A kind is named
// only when the span shows 1.5 cycles of the period; a slower swing seen for less than
// that (a short arc is fitted by many periods) but for 3 nominal periods of the
// measured kind is reported as slower, with the period so far.

#include <cstddef>
#include <optional>

#include "core/fit/bin_means.hpp"
#include "core/fit/fit_config.hpp"

namespace gyrod::core::fit {

struct KindHint {
  std::optional<MeasurementKind> kind;  ///< the other kind whose nominal range (/2 .. x2) holds the period
  double period_s = 0.0;                ///< the data's period (so far, unless confirmed)
  bool confirmed = false;               ///< the span holds 1.5 cycles of it
};

/// A hint when `period_s` lies outside the measured kind's range (nominal /2 .. x2) and
/// the span supports it (above).
[[nodiscard]] std::optional<KindHint> kind_for_period(double period_s, double span_s, const FitConfig& config);

/// The independent check on the bin means: (44)-(47) at each other kind's nominal
/// period; a hint when the swing found explains >= 90 % of the bin means' variance.
/// O(bins) per kind, no allocation.
[[nodiscard]] std::optional<KindHint> kind_from_bins(const BinMeans& bins, double span_s, const FitConfig& config);

/// In words into `out`: "period 84 s: this looks like a tape-zero swing, not gyro (~453 s)",
/// or for an unconfirmed slower swing "no gyro swing (~453 s) in 300 s: the data swing
/// slower (period ~1.2e+03 s so far)".
void describe(const KindHint& hint, const FitConfig& config, char* out, std::size_t size);

}  // namespace gyrod::core::fit
