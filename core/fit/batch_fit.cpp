#include "core/fit/batch_fit.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/fit/bin_means.hpp"
#include "core/fit/estimate_report.hpp"
#include "core/fit/least_squares.hpp"
#include "core/fit/normal_solve.hpp"
#include "core/fit/overtone_search.hpp"
#include "core/fit/robust_loss.hpp"
#include "core/fit/start_values.hpp"

namespace gyrod::core::fit {

namespace {

constexpr std::size_t kMinBatchSamples = 16;
constexpr int kMaxReweightings = 8;

double robust_sigma(std::vector<double> abs_residuals) {
  if (abs_residuals.empty()) return 0.0;
  const auto mid = abs_residuals.begin() + static_cast<std::ptrdiff_t>(abs_residuals.size() / 2);
  std::nth_element(abs_residuals.begin(), mid, abs_residuals.end());
  return 1.482602218505602 * *mid;
}

struct Stage {
  ParamVector x;
  ParamMatrix covariance;
  std::vector<double> weight;
  double noise_sigma = 0.0;
  double residual_rms = 0.0;
  double huber_threshold = 0.0;    // of the final weights; 0: plain least squares
  double prior_noise_sigma = 0.0;  // s that weighed the priors in the final solve
  std::int64_t used = 0;
  std::int64_t rejected = 0;
  int iterations = 0;
  bool ok = false;
};

// Covariance (H / s^2 + P)^-1 and the noise sigma at x for fixed weights.
bool covariance_at(const FitModel& model, const WeightedSamples& data, const PriorRows& priors, Stage& s) {
  const DataNormalMatrix n = data_normal_matrix(model, data, s.x);
  const double dof = n.weight_sum > 0 ? static_cast<double>(s.used) - model.size() : 0.0;
  if (!(dof > 0.0)) return false;
  s.noise_sigma = std::sqrt(n.weighted_square_sum / dof);
  s.residual_rms = std::sqrt(n.weighted_square_sum / n.weight_sum);
  const double noise2 = std::max(s.noise_sigma * s.noise_sigma, 1e-300);
  ParamMatrix information = n.jtwj / noise2;
  priors.add_information(information);
  ParamVector step;
  return solve_normal_equations(information, ParamVector::Zero(model.size()), 0.0, step, &s.covariance);
}

// Nonlinear least squares on the raw samples, reweighted until the robust weights and
// the parameters settle (IRLS).
Stage reweighted_fit(const FitModel& model, std::span<const double> t, std::span<const double> u,
                     const FitConfig& config, const ParamVector& start) {
  const PriorRows priors = PriorRows::from_config(model, config);
  Stage s;
  s.x = start;
  s.weight.assign(t.size(), 1.0);
  std::vector<double> residual(t.size());
  for (int round = 0; round < kMaxReweightings; ++round) {
    std::vector<double> abs_r(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      residual[i] = u[i] - model.value(s.x, t[i]);
      abs_r[i] = std::abs(residual[i]);
    }
    const RobustLossFunction loss(config.loss, config.huber_k, config.reject_k, robust_sigma(abs_r));
    s.huber_threshold = loss.active() ? config.huber_k * loss.scale_incr() : 0.0;
    double max_weight_change = 0.0;
    s.used = 0;
    s.rejected = 0;
    double sum_w_r2 = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const auto v = loss(residual[i]);
      max_weight_change = std::max(max_weight_change, std::abs(v.weight - s.weight[i]));
      s.weight[i] = v.weight;
      if (v.rejected) {
        ++s.rejected;
      } else {
        ++s.used;
        sum_w_r2 += v.weight * residual[i] * residual[i];
      }
    }
    const double dof = static_cast<double>(s.used) - model.size();
    if (!(dof > 0.0)) return s;
    const WeightedSamples data{t, u, s.weight};
    s.prior_noise_sigma = std::sqrt(sum_w_r2 / dof);
    const auto lm = levenberg_marquardt(model, data, priors, s.prior_noise_sigma, s.x);
    s.iterations += lm.iterations;
    const ParamVector previous = s.x;
    s.x = lm.x;
    s.ok = lm.ok && covariance_at(model, data, priors, s);
    if (!s.ok) return s;
    double max_move = 0.0;
    for (int k = 0; k < model.size(); ++k) {
      max_move = std::max(max_move, std::abs(s.x[k] - previous[k]) / std::sqrt(s.covariance(k, k)));
    }
    if (round > 0 && max_move < 1e-4 && max_weight_change < 1e-3) break;
    if (config.loss == RobustLoss::none && round > 0 && max_move < 1e-4) break;
  }
  return s;
}

}  // namespace

double median_interval_s(std::span<const double> t_s) {
  if (t_s.size() < 2) return 0.0;
  std::vector<double> d(t_s.size() - 1);
  for (std::size_t i = 1; i < t_s.size(); ++i) d[i - 1] = t_s[i] - t_s[i - 1];
  const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  return *mid;
}

namespace {

struct CleanInput {
  std::vector<double> t;
  std::vector<double> u;
  std::vector<std::size_t> index;  ///< position in the caller's arrays
  std::int64_t invalid = 0;
  double span = 0.0;
};

// The finite samples, in order; throws on malformed input.
CleanInput clean(std::span<const double> t_s, std::span<const double> u_incr, const FitConfig& config) {
  validate(config);
  if (t_s.size() != u_incr.size()) {
    throw InputError("batch fit: " + std::to_string(t_s.size()) + " times but " + std::to_string(u_incr.size()) +
                     " positions: give one time per position");
  }
  CleanInput in;
  in.t.reserve(t_s.size());
  in.u.reserve(t_s.size());
  in.index.reserve(t_s.size());
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    if (!std::isfinite(t_s[i]) || !std::isfinite(u_incr[i])) continue;
    if (!in.t.empty() && !(t_s[i] > in.t.back())) {
      throw InputError("batch fit: t_s[" + std::to_string(i) + "] = " + std::to_string(t_s[i]) +
                       " s does not follow the previous time " + std::to_string(in.t.back()) +
                       " s: times must increase");
    }
    in.t.push_back(t_s[i]);
    in.u.push_back(u_incr[i]);
    in.index.push_back(i);
  }
  in.invalid = static_cast<std::int64_t>(t_s.size() - in.t.size());
  in.span = in.t.empty() ? 0.0 : in.t.back() - in.t.front();
  return in;
}

BatchFitResult acquiring_result(const CleanInput& in, std::size_t inputs, const FitModel& model) {
  BatchFitResult out;
  out.model = model;
  out.flags.assign(inputs, SampleFlag::invalid);
  for (std::size_t i : in.index) out.flags[i] = SampleFlag::used;
  clear_to_acquiring(out.estimate, static_cast<std::int64_t>(in.t.size()), in.invalid, in.span);
  return out;
}

// Flags, parameters and the report of a finished stage.
void finish(const CleanInput& in, const FitConfig& config, const Stage& stage, BatchFitResult& out) {
  out.has_fit = true;
  out.x = stage.x;
  out.covariance = stage.covariance;
  out.noise_sigma_incr = stage.noise_sigma;
  out.huber_threshold_incr = stage.huber_threshold;
  out.prior_noise_sigma_incr = stage.prior_noise_sigma;
  for (std::size_t i = 0; i < in.t.size(); ++i) {
    const double w = stage.weight[i];
    out.flags[in.index[i]] = w == 1.0 ? SampleFlag::used : w > 0.0 ? SampleFlag::downweighted : SampleFlag::rejected;
  }
  if (!stage.ok) {
    set_criterion(out.estimate, "acquiring: the nonlinear fit did not converge");
    return;
  }
  SolvedFit solved;
  solved.model = &out.model;
  solved.x = stage.x;
  solved.covariance = stage.covariance;
  solved.residual_rms_incr = stage.residual_rms;
  solved.samples_used = stage.used;
  solved.samples_rejected = stage.rejected;
  solved.samples_invalid = in.invalid;
  solved.span_s = in.span;
  solved.bias = least_squares_bias(out.model, WeightedSamples{in.t, in.u, stage.weight}, stage.x, stage.covariance,
                                   stage.noise_sigma * stage.noise_sigma);
  report(solved, config, out.estimate);
}

}  // namespace

BatchFitResult fit_batch(std::span<const double> t_s, std::span<const double> u_incr, const FitConfig& config) {
  const CleanInput in = clean(t_s, u_incr, config);
  const std::vector<double>& t = in.t;
  const std::vector<double>& u = in.u;
  BatchFitResult out = acquiring_result(in, t_s.size(), FitModel(config.fit_drift, false));
  if (t.size() < kMinBatchSamples) {
    set_criterion(out.estimate, "acquiring: %zu valid samples, need at least %zu", t.size(), kMinBatchSamples);
    return out;
  }
  const double dt = median_interval_s(t);
  BinMeans bins(start_bin_length_s(config.nominal_period_s, dt), t.front());
  for (std::size_t i = 0; i < t.size(); ++i) bins.add(t[i], u[i]);
  StartFailure why = StartFailure::none;
  const auto start = start_values(bins, out.model, config, &why);
  if (!start) {
    const std::string_view reason = to_string(why);
    set_criterion(out.estimate, "acquiring: %.*s (span %.0f s)", static_cast<int>(reason.size()), reason.data(),
                  in.span);
    return out;
  }
  // Polish on the bin means (cheap), then the real timestamps.
  std::vector<double> bt;
  std::vector<double> bu;
  std::vector<double> bw;
  for (int k = 0; k < bins.size(); ++k) {
    if (bins[k].count <= 0) continue;
    bt.push_back(bins[k].mean_t_s());
    bu.push_back(bins[k].mean_u_incr());
    bw.push_back(bins[k].count);
  }
  ParamVector x = *start;
  {
    // The priors weigh against the data as against samples of the noise sigma at the start.
    std::vector<double> abs_r(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) abs_r[i] = std::abs(u[i] - out.model.value(x, t[i]));
    const PriorRows priors = PriorRows::from_config(out.model, config);
    const auto polished =
        levenberg_marquardt(out.model, WeightedSamples{bt, bu, bw}, priors, robust_sigma(std::move(abs_r)), x);
    if (polished.ok) x = polished.x;
    out.iterations += polished.iterations;
  }
  Stage stage = reweighted_fit(out.model, t, u, config, x);
  out.iterations += stage.iterations;
  if (stage.ok && config.fit_overtone) {
    std::vector<double> residual(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) residual[i] = u[i] - out.model.value(stage.x, t[i]);
    OvertoneSearch search;
    search.min_rad_s = config.overtone_min_rad_s;
    search.max_rad_s = config.overtone_max_rad_s;
    search.frame_interval_s = dt;
    search.max_points = 1 << 18;
    if (const auto over = find_overtone(t, residual, search)) {
      const FitModel full(config.fit_drift, true);
      ParamVector xo = full.convert(out.model, stage.x);
      xo[full.index(Param::over_cos)] = over->cos_incr;
      xo[full.index(Param::over_sin)] = over->sin_incr;
      xo[full.index(Param::over_omega)] = over->omega_rad_s;
      Stage with = reweighted_fit(full, t, u, config, xo);
      out.iterations += with.iterations;
      if (with.ok) {
        out.model = full;
        stage = std::move(with);
      }
    }
  }
  finish(in, config, stage, out);
  return out;
}

BatchFitResult refit_batch(std::span<const double> t_s, std::span<const double> u_incr, const FitConfig& config,
                           const FitModel& model, const ParamVector& start) {
  const CleanInput in = clean(t_s, u_incr, config);
  BatchFitResult out = acquiring_result(in, t_s.size(), model);
  if (in.t.size() <= static_cast<std::size_t>(model.size()) || start.size() != model.size()) {
    set_criterion(out.estimate, "acquiring: %zu valid samples for %d parameters", in.t.size(), model.size());
    return out;
  }
  const Stage stage = reweighted_fit(model, in.t, in.u, config, start);
  out.iterations = stage.iterations;
  finish(in, config, stage, out);
  return out;
}

}  // namespace gyrod::core::fit
