#include "core/fit/estimate_report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/fit/kind_check.hpp"

namespace gyrod::core::fit {

std::string_view to_string(FitState state) {
  switch (state) {
    case FitState::acquiring:
      return "acquiring";
    case FitState::estimating:
      return "estimating";
    case FitState::converged:
      return "converged";
    case FitState::suspect:
      return "suspect";
  }
  return "unknown";
}

std::string_view to_string(FitEventKind kind) {
  switch (kind) {
    case FitEventKind::rejected_run:
      return "rejected_run";
    case FitEventKind::rejected_run_end:
      return "rejected_run_end";
    case FitEventKind::suspect:
      return "suspect";
    case FitEventKind::suspect_end:
      return "suspect_end";
  }
  return "unknown";
}

namespace {

double sigma_of(const ParamMatrix& cov, int i) {
  return std::sqrt(cov(i, i));
}

ParameterEstimate param(const ParamVector& x, const ParamMatrix& cov, int i) {
  return {x[i], sigma_of(cov, i)};
}

// sqrt(g^T C g) over the (a1, a2) block.
double propagate(const ParamMatrix& cov, int i, int j, double gi, double gj) {
  const double v = gi * gi * cov(i, i) + 2.0 * gi * gj * cov(i, j) + gj * gj * cov(j, j);
  return std::sqrt(std::max(v, 0.0));
}

}  // namespace

ParameterEstimate amplitude_of(const ParamVector& x, const ParamMatrix& cov, int ci, int si) {
  const double a1 = x[ci];
  const double a2 = x[si];
  const double amp = std::hypot(a1, a2);
  if (amp == 0.0) return {0.0, std::sqrt(std::max(cov(ci, ci), cov(si, si)))};
  return {amp, propagate(cov, ci, si, a1 / amp, a2 / amp)};
}

ParameterEstimate phase_of(const ParamVector& x, const ParamMatrix& cov, int ci, int si) {
  const double a1 = x[ci];
  const double a2 = x[si];
  const double amp2 = a1 * a1 + a2 * a2;
  double phi = std::atan2(-a2, a1);  // a1 = A cos phi, a2 = -A sin phi (42)
  if (phi < 0.0) phi += 2.0 * std::numbers::pi;
  if (amp2 == 0.0) return {phi, std::numbers::pi};
  // d phi = (a2 da1 - a1 da2) / A^2
  return {phi, propagate(cov, ci, si, a2 / amp2, -a1 / amp2)};
}

DeterminationLimits DeterminationLimits::relaxed(double factor) const {
  DeterminationLimits r = *this;
  r.max_phase_spread_rad *= factor;
  r.min_amplitude_snr /= factor;
  r.max_mean_sigma_fraction *= factor;
  r.max_bias_fraction *= factor;
  r.min_span_periods /= factor;
  return r;  // the period range and the overtone's significance stay as they are
}

void clear_to_acquiring(FitEstimate& out, std::int64_t used, std::int64_t invalid, double span_s) {
  out.state = FitState::acquiring;
  out.mean_incr.reset();
  out.mean_sigma_stat_incr.reset();
  out.mean_sigma_sys_incr.reset();
  out.likely_kind.reset();
  out.omega_rad_s.reset();
  out.amplitude_incr.reset();
  out.damping_per_s.reset();
  out.phase_rad.reset();
  out.drift_incr_per_s.reset();
  out.overtone.reset();
  out.residual_rms_incr.reset();
  out.time_to_target_s.reset();
  out.samples_used = used;
  out.samples_rejected = 0;
  out.samples_invalid = invalid;
  out.span_s = span_s;
}

void report(const SolvedFit& fit, const FitConfig& config, FitEstimate& out, const DeterminationLimits& limits) {
  const FitModel& m = *fit.model;
  const ParamVector& x = fit.x;
  const ParamMatrix& c = fit.covariance;
  clear_to_acquiring(out, fit.samples_used, fit.samples_invalid, fit.span_s);
  out.samples_rejected = fit.samples_rejected;
  out.residual_rms_incr = fit.residual_rms_incr;

  bool finite = c.allFinite() && x.allFinite();
  for (int i = 0; finite && i < m.size(); ++i) finite = c(i, i) > 0.0;
  if (!finite) {
    set_criterion(out, "acquiring: the oscillation is not determined yet (singular normal equations)");
    return;
  }
  const int iw = m.index(Param::main_omega);
  const int il = m.index(Param::main_damping);
  const int ib = m.index(Param::mean);
  const int ic = m.index(Param::main_cos);
  const int is = m.index(Param::main_sin);
  const double phase_spread = sigma_of(c, iw) * fit.span_s;
  const double envelope_spread = sigma_of(c, il) * fit.span_s;
  const ParameterEstimate amp = amplitude_of(x, c, ic, is);
  const ParameterEstimate b = param(x, c, ib);

  if (!fit.settled) {
    set_criterion(out, "acquiring: the fit is still moving by more than a sigma per pass");
    return;
  }
  if (!(x[iw] > 0.0)) {
    set_criterion(out, "acquiring: no oscillation found (w %.3g rad/s)", x[iw]);
    return;
  }
  const double period = 2.0 * std::numbers::pi / x[iw];
  if (!config.omega_prior_rad_s && !(period <= config.nominal_period_s * limits.period_range_factor &&
                                     period >= config.nominal_period_s / limits.period_range_factor)) {
    if (const auto hint = kind_for_period(period, fit.span_s, config)) {
      // The wrong kind (kind_check.hpp): say which kind the data look like.
      std::array<char, 160> words{};
      describe(*hint, config, words.data(), words.size());
      set_criterion(out, "acquiring: %s", words.data());
      if (hint->confirmed) out.likely_kind = hint->kind;
      return;
    }
    set_criterion(out, "acquiring: fitted period %.3g s is not within %.3g..%.3g s (nominal_period_s / %g .. x %g)",
                  period, config.nominal_period_s / limits.period_range_factor,
                  config.nominal_period_s * limits.period_range_factor, limits.period_range_factor,
                  limits.period_range_factor);
    return;
  }
  const double longer_period = std::max(period, config.nominal_period_s);
  if (!config.omega_prior_rad_s && !(fit.span_s >= limits.min_span_periods * longer_period)) {
    set_criterion(out, "acquiring: span %.0f s < %.2g of the period (%.0f s)", fit.span_s, limits.min_span_periods,
                  longer_period);
    return;
  }
  if (!(phase_spread <= limits.max_phase_spread_rad)) {
    set_criterion(out, "acquiring: w not determined yet: sigma_w * span = %.2g rad > %.2g", phase_spread,
                  limits.max_phase_spread_rad);
    return;
  }
  if (!(envelope_spread <= limits.max_phase_spread_rad)) {
    set_criterion(out, "acquiring: damping not determined yet: sigma_lam * span = %.2g > %.2g", envelope_spread,
                  limits.max_phase_spread_rad);
    return;
  }
  if (!(amp.value >= limits.min_amplitude_snr * amp.sigma)) {
    set_criterion(out, "acquiring: no significant oscillation: A/sigma_A = %.2g < %.2g", amp.value / amp.sigma,
                  limits.min_amplitude_snr);
    return;
  }
  if (!fit.bias) {
    set_criterion(out, "acquiring: the bias of the short span is not estimated yet");
    return;
  }
  const double bias_b = (*fit.bias)[ib] / b.sigma;
  const double bias_w = (*fit.bias)[iw] / sigma_of(c, iw);
  if (!(std::abs(bias_b) <= limits.max_bias_fraction && std::abs(bias_w) <= limits.max_bias_fraction)) {
    set_criterion(out, "acquiring: span too short: least-squares bias %.2g sigma_b, %.2g sigma_w > %.2g", bias_b,
                  bias_w, limits.max_bias_fraction);
    return;
  }
  if (!(b.sigma <= limits.max_mean_sigma_fraction * amp.value)) {
    set_criterion(out, "acquiring: mean not determined yet: sigma_b = %.2g incr > %.2g A", b.sigma,
                  limits.max_mean_sigma_fraction);
    return;
  }

  // The reported sigmas: the statistical ones inflated for residual correlation, the
  // mean's with its systematic part in quadrature (docs/fitter.md, "Checks").
  const double k = std::max(1.0, fit.sigma_inflation);
  const auto inflated = [k](ParameterEstimate e) {
    e.sigma *= k;
    return e;
  };
  const double stat = b.sigma * k;
  const double sys = std::max(0.0, fit.systematic_sigma_incr);
  const double total = std::hypot(stat, sys);
  out.mean_incr = ParameterEstimate{b.value, total};
  out.mean_sigma_stat_incr = stat;
  out.mean_sigma_sys_incr = sys;
  out.omega_rad_s = inflated(param(x, c, iw));
  out.damping_per_s = inflated(param(x, c, il));
  out.amplitude_incr = inflated(amp);
  out.phase_rad = inflated(phase_of(x, c, ic, is));
  if (m.has_drift()) out.drift_incr_per_s = inflated(param(x, c, m.index(Param::drift)));
  if (m.has_overtone()) {
    const int oc = m.index(Param::over_cos);
    const int os = m.index(Param::over_sin);
    const ParameterEstimate a2 = amplitude_of(x, c, oc, os);
    if (a2.value >= limits.min_overtone_snr * a2.sigma) {
      out.overtone =
          OvertoneEstimate{inflated(a2), inflated(param(x, c, m.index(Param::over_damping))),
                           inflated(param(x, c, m.index(Param::over_omega))), inflated(phase_of(x, c, oc, os))};
    }
  }
  // What the total is made of, when it is more than the white-noise sigma.
  std::array<char, 96> parts{};
  if (k > 1.0 || sys > 0.0) {
    std::snprintf(parts.data(), parts.size(), " (statistical %.2e, x%.2f for correlated residuals; systematic %.2e)",
                  stat, k, sys);
  }
  const double target = config.target_mean_sigma_incr;
  if (total <= target) {
    out.state = FitState::converged;
    out.time_to_target_s = 0.0;
    set_criterion(out, "converged: sigma_b %.2e incr <= target %.2e incr%s", total, target, parts.data());
  } else if (sys >= target) {
    out.state = FitState::estimating;
    set_criterion(out, "estimating: sigma_b %.2e incr > target %.2e incr: its systematic part alone is %.2e%s", total,
                  target, sys, parts.data());
  } else {
    out.state = FitState::estimating;
    set_criterion(out, "estimating: sigma_b %.2e incr > target %.2e incr%s", total, target, parts.data());
  }
}

}  // namespace gyrod::core::fit
