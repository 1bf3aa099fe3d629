#include "core/fit/kind_check.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/fit/start_values.hpp"

namespace gyrod::core::fit {

namespace {

constexpr double kRangeFactor = 2.0;  // as DeterminationLimits::period_range_factor
constexpr double kMinExplained = 0.9;
constexpr std::array kKinds = {MeasurementKind::tape_zero, MeasurementKind::gyro, MeasurementKind::tracking};

bool within(double period_s, double nominal_s) {
  return period_s >= nominal_s / kRangeFactor && period_s <= nominal_s * kRangeFactor;
}

// Share of the bin means' variance (weights: counts) that the main model explains.
double explained(const BinMeans& bins, const FitModel& model, const ParamVector& x) {
  std::array<double, kMaxParams> row;
  double n = 0.0;
  double sum = 0.0;
  for (int k = 0; k < bins.size(); ++k) {
    n += bins[k].count;
    sum += bins[k].sum_u_incr;
  }
  if (!(n > 0.0)) return 0.0;
  const double mean = sum / n;
  double total = 0.0;
  double left = 0.0;
  for (int k = 0; k < bins.size(); ++k) {
    const auto& b = bins[k];
    if (b.count <= 0) continue;
    const double r = b.mean_u_incr() - model.bin_mean_and_gradient(x, b.mean_t_s(), b.var_t_s2(), row.data());
    const double d = b.mean_u_incr() - mean;
    left += b.count * r * r;
    total += b.count * d * d;
  }
  return total > 0.0 ? 1.0 - left / total : 0.0;
}

}  // namespace

std::optional<KindHint> kind_for_period(double period_s, double span_s, const FitConfig& config) {
  const double nominal = config.nominal_period_s;
  if (!(period_s > 0.0) || within(period_s, nominal)) return std::nullopt;
  KindHint hint;
  hint.period_s = period_s;
  hint.confirmed = span_s >= 1.5 * period_s;
  if (!hint.confirmed && !(period_s > nominal && span_s >= 3.0 * nominal)) return std::nullopt;
  for (const MeasurementKind k : kKinds) {
    if (k != config.kind && within(period_s, FitConfig::defaults_for(k).nominal_period_s)) hint.kind = k;
  }
  return hint;
}

std::optional<KindHint> kind_from_bins(const BinMeans& bins, double span_s, const FitConfig& config) {
  for (const MeasurementKind k : kKinds) {
    if (k == config.kind) continue;
    const FitConfig other = FitConfig::defaults_for(k);
    const auto lp = linear_prediction(bins, other.nominal_period_s, other.fit_drift);
    if (!lp || !(lp->omega_rad_s > 0.0)) continue;
    const auto hint = kind_for_period(2.0 * std::numbers::pi / lp->omega_rad_s, span_s, config);
    if (!hint) continue;
    const FitModel model(other.fit_drift, false);
    const auto x = linear_parameters(bins, model, lp->omega_rad_s, lp->damping_per_s);
    if (x && explained(bins, model, *x) >= kMinExplained) return hint;
  }
  return std::nullopt;
}

void describe(const KindHint& hint, const FitConfig& config, char* out, std::size_t size) {
  const std::string_view measured = to_string(config.kind);
  const std::string_view seen = hint.kind ? to_string(*hint.kind) : std::string_view();
  const auto m = static_cast<int>(measured.size());
  const auto k = static_cast<int>(seen.size());
  if (hint.confirmed && hint.kind) {
    std::snprintf(out, size, "period %.3g s: this looks like a %.*s swing, not %.*s (~%.3g s)", hint.period_s, k,
                  seen.data(), m, measured.data(), config.nominal_period_s);
  } else if (hint.confirmed) {
    std::snprintf(out, size, "period %.3g s: no kind swings so; %.*s swings at ~%.3g s", hint.period_s, m,
                  measured.data(), config.nominal_period_s);
  } else {
    std::snprintf(out, size, "no %.*s swing (~%.3g s) yet: the data swing slower (period ~%.3g s so far%s%.*s%s)", m,
                  measured.data(), config.nominal_period_s, hint.period_s, hint.kind ? ": a " : "", k, seen.data(),
                  hint.kind ? " swing?" : "");
  }
}

}  // namespace gyrod::core::fit
