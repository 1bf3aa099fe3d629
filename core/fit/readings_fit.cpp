#include "core/fit/readings_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <Eigen/Dense>

#include "core/error.hpp"
#include "core/fit/batch_fit.hpp"
#include "core/fit/estimate_report.hpp"
#include "core/fit/fit_model.hpp"
#include "core/fit/least_squares.hpp"

namespace gyrod::core::fit {

namespace {

constexpr double kGonPerCircle = 400.0;
constexpr int kFitParameters = 5;  // b, a1, a2, lam, w
constexpr std::size_t kMaxGridPoints = 20000;
// The externally studentised residual (of the weighted fit) beyond which a reading is a
// blunder: a good reading on ~10 degrees of freedom exceeds 6 with probability ~1e-4.
constexpr double kBlunderLimit = 6.0;
constexpr int kWeightRounds = 3;
// The weights stay within this ratio: if the real timing scatter is far from the assumed
// one (readings from a link have none), a steeper shape made sigma_N too small by 40 %.
constexpr double kMaxWeightRatio = 10.0;

// (-200, 200]
double wrap_difference_gon(double d) {
  d -= kGonPerCircle * std::floor(d / kGonPerCircle);
  if (d > kGonPerCircle / 2.0) d -= kGonPerCircle;
  return d;
}

// [0, 400)
double wrap_direction_gon(double d) {
  d -= kGonPerCircle * std::floor(d / kGonPerCircle);
  return d >= kGonPerCircle ? d - kGonPerCircle : d;
}

std::string text(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buffer[200];
  std::snprintf(buffer, sizeof buffer, format, a, b, c);
  return buffer;
}

// The best sinusoid b + a1 cos wt + a2 sin wt at one frequency: its residual sum of squares.
struct Sinusoid {
  double rss = 0.0;
  double b = 0.0;
  double a1 = 0.0;
  double a2 = 0.0;
  bool ok = false;
};

Sinusoid best_sinusoid(const std::vector<double>& t, const std::vector<double>& y, double omega) {
  Eigen::Matrix3d n = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Eigen::Vector3d row(1.0, std::cos(omega * t[i]), std::sin(omega * t[i]));
    n += row * row.transpose();
    r += row * y[i];
  }
  const Eigen::LDLT<Eigen::Matrix3d> solver(n);
  Sinusoid s;
  if (solver.info() != Eigen::Success || !solver.isPositive()) return s;
  const Eigen::Vector3d x = solver.solve(r);
  if (!x.allFinite()) return s;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double e = y[i] - (x[0] + x[1] * std::cos(omega * t[i]) + x[2] * std::sin(omega * t[i]));
    s.rss += e * e;
  }
  s.b = x[0];
  s.a1 = x[1];
  s.a2 = x[2];
  s.ok = std::isfinite(s.rss);
  return s;
}

// Start values by a least-squares periodogram over the configured band; the sampling
// limits the band from above (irregular readings still alias beyond ~pi / median step).
std::optional<ParamVector> start_values(const std::vector<double>& t, const std::vector<double>& y,
                                        const ReadingsFitConfig& config, const FitModel& model, double span_s) {
  const double median_step_s = median_interval_s(t);
  const double omega_min = 2.0 * std::numbers::pi / config.max_period_s;
  double omega_max = 2.0 * std::numbers::pi / config.min_period_s;
  if (median_step_s > 0.0) omega_max = std::min(omega_max, std::numbers::pi / median_step_s);
  if (!(omega_max > omega_min)) return std::nullopt;
  // Steps of 0.1 rad of phase over the span: the minimum cannot fall between two points.
  const double step = std::max(0.1 / span_s, (omega_max - omega_min) / static_cast<double>(kMaxGridPoints));
  double best_omega = 0.0;
  Sinusoid best;
  std::vector<std::pair<double, double>> grid;  // (omega, rss)
  for (double omega = omega_min; omega <= omega_max; omega += step) {
    const Sinusoid s = best_sinusoid(t, y, omega);
    if (!s.ok) continue;
    grid.emplace_back(omega, s.rss);
    if (!best.ok || s.rss < best.rss) {
      best = s;
      best_omega = omega;
    }
  }
  if (!best.ok) return std::nullopt;
  // A parabola through the minimum and its neighbours refines w.
  const auto it = std::find_if(grid.begin(), grid.end(), [&](const auto& g) { return g.first == best_omega; });
  if (it != grid.begin() && it + 1 != grid.end()) {
    const double r0 = (it - 1)->second;
    const double r1 = it->second;
    const double r2 = (it + 1)->second;
    const double denominator = r0 - 2.0 * r1 + r2;
    if (denominator > 0.0) {
      const double shift = 0.5 * (r0 - r2) / denominator;
      const double refined = best_omega + std::clamp(shift, -1.0, 1.0) * step;
      const Sinusoid s = best_sinusoid(t, y, refined);
      if (s.ok && s.rss <= best.rss) {
        best = s;
        best_omega = refined;
      }
    }
  }
  ParamVector x = ParamVector::Zero(model.size());
  x[model.index(Param::mean)] = best.b;
  x[model.index(Param::main_cos)] = best.a1;
  x[model.index(Param::main_sin)] = best.a2;
  x[model.index(Param::main_damping)] = 0.0;
  x[model.index(Param::main_omega)] = best_omega;
  return x;
}

// Hand-typed readings carry a timing scatter: its error is the swing's speed v_i times
// the scatter, so the errors are heteroscedastic (large at the zero crossings, small at
// the turning points) and the plain fit's covariance understates sigma_w: a timing error
// looks like a phase error, and w and phi absorb much of it. The weighted refit gives
// reading i the weight 1 / (s_r^2 + v_i^2 s_t^2) of the configured reading error s_r and
// timing scatter s_t (v from the fit, iterated); the residuals then scale the covariance
// (so a wrong s_r or s_t changes the weights' shape, not the honesty of the total).
struct WeightedFit {
  ParamVector x;
  ParamMatrix covariance;  ///< scaled by the weighted residual variance
  std::vector<double> weight;
  double noise_variance = 0.0;  ///< of unit weight
  double residual_rms = 0.0;
  bool ok = false;
};

WeightedFit weighted_refit(const std::vector<double>& t, const std::vector<double>& y, const FitModel& model,
                           const ParamVector& start, double reading_sigma_gon, double timing_sigma_s) {
  WeightedFit out;
  const std::size_t n = t.size();
  const double dof = static_cast<double>(n) - model.size();
  if (!(dof > 1.0)) return out;
  std::vector<double> weight(n, 1.0);
  ParamVector x = start;
  const double reading2 = reading_sigma_gon * reading_sigma_gon;
  const double timing2 = timing_sigma_s * timing_sigma_s;
  for (int round = 0; round < kWeightRounds; ++round) {
    const OscillationModel signal = model.to_oscillation_model(x);
    double weight_sum = 0.0;
    double max_variance = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double v = signal.velocity_at(t[i]);
      weight[i] = reading2 + v * v * timing2;  // the variance first
      max_variance = std::max(max_variance, weight[i]);
    }
    for (std::size_t i = 0; i < n; ++i) {
      weight[i] = 1.0 / std::max(weight[i], max_variance / kMaxWeightRatio);
      weight_sum += weight[i];
    }
    for (double& w : weight) w *= static_cast<double>(n) / weight_sum;
    const WeightedSamples data{t, y, weight};
    const auto lm = levenberg_marquardt(model, data, PriorRows{}, 1.0, x);
    if (!lm.ok) return out;
    x = lm.x;
    const DataNormalMatrix normal_matrix = data_normal_matrix(model, data, x);
    const double s2 = normal_matrix.weighted_square_sum / dof;
    const ParamMatrix inverse = normal_matrix.jtwj.inverse();
    if (!inverse.allFinite() || !(s2 > 0.0)) return out;
    out.covariance = s2 * inverse;
    out.noise_variance = s2;
    out.residual_rms = std::sqrt(normal_matrix.weighted_square_sum / normal_matrix.weight_sum);
  }
  out.x = x;
  out.weight = std::move(weight);
  out.ok = true;
  return out;
}

// The reading whose externally studentised residual sqrt(w_i) r_i / (s_(i) sqrt(1 - h_ii))
// in the weighted fit is the largest, if it exceeds kBlunderLimit; s_(i) is the residual
// sigma without reading i, h_ii the leverage (Baarda's data snooping).
std::optional<std::size_t> worst_blunder(const std::vector<double>& t, const std::vector<double>& y,
                                         const FitModel& model, const WeightedFit& fit) {
  const double dof = static_cast<double>(t.size()) - model.size();
  if (!(dof > 1.0) || !(fit.noise_variance > 0.0)) return std::nullopt;
  const double s2 = fit.noise_variance;
  std::optional<std::size_t> worst;
  double worst_t = kBlunderLimit;
  std::array<double, kMaxParams> row{};
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double r = std::sqrt(fit.weight[i]) * (y[i] - model.value_and_gradient(fit.x, t[i], row.data()));
    const Eigen::Map<const Eigen::VectorXd> j(row.data(), model.size());
    const double h = fit.weight[i] * (j.transpose() * fit.covariance * j)(0, 0) / s2;
    if (!(h < 1.0)) continue;
    const double s2_without = (dof * s2 - r * r / (1.0 - h)) / (dof - 1.0);
    if (!(s2_without > 0.0)) continue;
    const double studentised = std::abs(r) / std::sqrt(s2_without * (1.0 - h));
    if (studentised > worst_t) {
      worst_t = studentised;
      worst = i;
    }
  }
  return worst;
}

}  // namespace

ReadingsFit fit_readings(std::span<const CircleReading> readings, const ReadingsFitConfig& config) {
  ReadingsFit out;
  out.readings = readings.size();
  std::vector<CircleReading> sorted(readings.begin(), readings.end());
  for (const auto& r : sorted) {
    if (!std::isfinite(r.t_s) || !std::isfinite(r.hz_gon)) {
      throw InputError("tracking readings: a reading is not a finite number (t_s, hz_gon)");
    }
    if (r.hz_gon < 0.0 || r.hz_gon >= kGonPerCircle) {
      throw InputError(
          text("tracking readings: hz %.6g gon at t = %.3f s is not a direction in [0, 400) gon", r.hz_gon, r.t_s));
    }
  }
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const CircleReading& a, const CircleReading& b) { return a.t_s < b.t_s; });
  for (std::size_t i = 1; i < sorted.size(); ++i) {
    if (!(sorted[i].t_s > sorted[i - 1].t_s)) {
      throw InputError(text("tracking readings: two readings at t = %.3f s; keep one", sorted[i].t_s));
    }
  }
  if (sorted.size() < config.min_readings) {
    out.reason = text("%.0f readings, need at least %.0f over %.0f%% of a swing", static_cast<double>(sorted.size()),
                      static_cast<double>(config.min_readings), 100.0 * config.min_span_periods);
    return out;
  }
  out.span_s = sorted.back().t_s - sorted.front().t_s;
  const double needed_span_s = config.min_span_periods * config.nominal_period_s;
  if (out.span_s < needed_span_s) {
    out.reason = text("the readings span %.0f s; they need at least %.0f s (%.2f of the swing's period)", out.span_s,
                      needed_span_s, config.min_span_periods);
    return out;
  }

  // Positions relative to the first reading: the swing never nears 200 gon, so a run
  // across the 0/400 gon boundary unwraps by taking differences.
  const double reference_gon = sorted.front().hz_gon;
  std::vector<double> t(sorted.size());  // shrink when data snooping removes blunders
  std::vector<double> y(sorted.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    t[i] = sorted[i].t_s;
    y[i] = wrap_difference_gon(sorted[i].hz_gon - reference_gon);
  }
  const FitModel model(false, false);
  const auto start = start_values(t, y, config, model, out.span_s);
  if (!start) {
    out.reason = "the readings show no swing in the band searched";
    return out;
  }
  FitConfig fit = FitConfig::defaults_for(MeasurementKind::tracking);
  fit.nominal_period_s = 2.0 * std::numbers::pi / (*start)[model.index(Param::main_omega)];
  fit.fit_drift = false;
  fit.fit_overtone = false;
  fit.loss = RobustLoss::none;  // blunders are found by data snooping (below): Huber weights from the MAD of a
                                // dozen residuals scatter too much to keep the sigma honest
  fit.expected_duration_s = 0.0;
  BatchFitResult result = refit_batch(t, y, fit, model, *start);
  WeightedFit weighted;
  for (;;) {
    const FitEstimate& e = result.estimate;
    if (e.state == FitState::acquiring || !e.mean_incr || !e.omega_rad_s) {
      const std::string_view why = e.criterion_text();
      out.reason = std::string(why.starts_with("acquiring: ") ? why.substr(11) : why);
      if (out.reason.empty()) out.reason = "the readings do not determine the swing";
      return out;
    }
    weighted = weighted_refit(t, y, model, result.x, config.reading_sigma_gon, config.timing_sigma_s);
    if (!weighted.ok) {
      out.reason = "the weighted refit of the readings did not converge";
      return out;
    }
    // A mistyped digit: leave the worst reading out and fit again.
    if (!config.robust || t.size() <= config.min_readings) break;
    const auto worst = worst_blunder(t, y, model, weighted);
    if (!worst) break;
    t.erase(t.begin() + static_cast<std::ptrdiff_t>(*worst));
    y.erase(y.begin() + static_cast<std::ptrdiff_t>(*worst));
    ++out.rejected;
    result = refit_batch(t, y, fit, model, weighted.x);
  }
  out.used = t.size();
  const double dof = static_cast<double>(t.size()) - kFitParameters;
  if (!(dof > 2.0)) {
    out.reason = text("%.0f readings used for 5 parameters: too few to estimate their scatter", dof + kFitParameters);
    return out;
  }
  // Student's t: an estimated variance on `dof` degrees of freedom.
  const double inflation = std::sqrt(dof / (dof - 2.0));
  const auto parameter = [&](Param p) {
    const int k = model.index(p);
    return ParameterEstimate{weighted.x[k], std::sqrt(weighted.covariance(k, k)) * inflation};
  };
  out.determined = true;
  out.w1k_rad_s = parameter(Param::main_omega);
  out.mean_gon = parameter(Param::mean);
  out.mean_gon->value = wrap_direction_gon(reference_gon + out.mean_gon->value);
  out.damping_per_s = parameter(Param::main_damping);
  ParameterEstimate amplitude =
      amplitude_of(weighted.x, weighted.covariance, model.index(Param::main_cos), model.index(Param::main_sin));
  amplitude.sigma *= inflation;
  out.amplitude_gon = amplitude;
  out.residual_rms_gon = weighted.residual_rms;
  return out;
}

}  // namespace gyrod::core::fit
