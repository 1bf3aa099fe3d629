#pragma once
// Numbers, durations and fit states as gyroctl prints them for people: a value with its
// sigma to the sigma's precision (two significant digits), durations in h/min/s, the fit
// state in words that say what to do.

#include <optional>
#include <string>
#include <string_view>

namespace gyrod::tools::gyroctl {

/// `x` with `decimals` digits after the point; `plus`: "+" before positive numbers.
[[nodiscard]] std::string fixed(double x, int decimals, bool plus = false);

/// Decimals that show `sigma` with two significant digits (0 ... 12).
[[nodiscard]] int decimals_for_sigma(double sigma);

/// "0.08114 ± 0.00021" (value to the sigma's precision), or the value alone with
/// `fallback_decimals` when there is no sigma. `plus` as in fixed().
[[nodiscard]] std::string value_sigma(double value, std::optional<double> sigma, int fallback_decimals = 4,
                                      bool plus = false);

/// "12 s", "2 min 10 s", "1 h 05 min"; below 10 s with one decimal.
[[nodiscard]] std::string duration_text(double seconds);

/// The period 2π/ω in s.
[[nodiscard]] double period_s(double omega_rad_s);

/// The fit state in words: "converged: you may stop", "estimating: keep going", ...
[[nodiscard]] std::string state_words(std::string_view state);

/// The text up to " (" of gyrod's source description, plus "640x480 GREY 25 fps" from
/// the JSON that follows it, if there is any.
[[nodiscard]] std::string short_source(const std::string& source);

}  // namespace gyrod::tools::gyroctl
