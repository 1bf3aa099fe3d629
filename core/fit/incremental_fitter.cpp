#include "core/fit/incremental_fitter.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <string_view>

#include "core/error.hpp"
#include "core/fit/estimate_report.hpp"
#include "core/fit/normal_solve.hpp"
#include "core/fit/overtone_search.hpp"
#include "core/fit/time_to_target.hpp"

namespace gyrod::core::fit {

namespace {

constexpr std::int64_t kMinSamples = 33;  // 32 intervals give the frame interval
constexpr int kMaxPassesPerFrame = 2;
constexpr std::int64_t kOvertoneWindow = 16384;
constexpr std::int64_t kFirstOvertoneSearch = 1024;
constexpr std::int64_t kPredictEvery = 25;
constexpr double kSettledChi2 = 2.0;
constexpr double kImmaterialChi2 = 1e-2;
constexpr double kEnterMove = 0.5;  // sigma per frame
constexpr double kStayMove = 1.0;
constexpr int kSteadyFrames = 25;
constexpr std::int64_t kSearchBudget = 4096;
// Checks (docs/fitter.md, "Checks").
constexpr double kChi2Leave = 0.75;       // a failing chi-square check passes again below 0.75 x its limit
constexpr double kWhitenessLeave = 0.6;   // likewise the block-variance ratio (which must be significant)
constexpr double kBlocksPerPeriod = 256;  // the shortest block: 1/256 of the nominal period ...
constexpr double kMinFramesPerBlock = 4;  // ... and at least 4 frames

// The parts, one after the other, into `out`, truncated to fit (NUL-terminated).
void put_text(FitText& out, std::initializer_list<std::string_view> parts) {
  std::size_t n = 0;
  for (const std::string_view part : parts) {
    const std::size_t k = std::min(part.size(), out.size() - 1 - n);
    std::copy_n(part.data(), k, out.data() + n);
    n += k;
  }
  out[n] = '\0';
}

std::int64_t reserve_for(const FitConfig& c) {
  validate(c);  // before anything is allocated
  return static_cast<std::int64_t>(std::ceil(c.expected_duration_s * c.expected_frame_rate_hz)) + 1;
}

}  // namespace

IncrementalFitter::IncrementalFitter(const FitConfig& config) : config_(config), store_(reserve_for(config)) {
  overtone_t_s_.reserve(kOvertoneWindow);
  overtone_r_incr_.reserve(kOvertoneWindow);
  clear_to_acquiring(estimate_, 0, 0, 0.0);
  set_criterion(estimate_, "acquiring: no samples yet");
  rejections_.configure(config_.rejection_window_s, config_.rejected_run_s, config_.suspect_rejected_fraction);
}

void IncrementalFitter::set_systematic_sigma_incr(double sigma_incr) {
  if (!(std::isfinite(sigma_incr) && sigma_incr >= 0.0)) {
    throw InputError("fit: systematic sigma " + std::to_string(sigma_incr) + " incr: must be finite and >= 0");
  }
  systematic_sigma_incr_ = sigma_incr;
}

void IncrementalFitter::set_outside_doubt(std::string_view reason) {
  const std::size_t n = std::min(reason.size(), outside_doubt_.size() - 1);
  std::copy_n(reason.data(), n, outside_doubt_.data());
  outside_doubt_[n] = '\0';
}

void IncrementalFitter::set_systematic_field(const SystematicField& field) {
  field_ = field;
  if (field_.empty()) field_sigma_incr_ = 0.0;
}

SampleOutcome IncrementalFitter::add_sample(double t_s, double position_incr, double sigma_incr) {
  estimate_.event.reset();
  if (!std::isfinite(t_s) || !std::isfinite(position_incr)) {
    estimate_.samples_invalid = ++invalid_;
    return SampleOutcome::not_finite;
  }
  const std::int64_t n = store_.size();
  if (n > 0 && !(t_s > last_t_s_)) {
    estimate_.samples_invalid = ++invalid_;
    return SampleOutcome::time_not_increasing;
  }
  if (n == 0) {
    first_t_s_ = t_s;
  } else if (intervals_seen_ < static_cast<int>(first_intervals_s_.size())) {
    first_intervals_s_[static_cast<std::size_t>(intervals_seen_++)] = t_s - last_t_s_;
  }
  last_t_s_ = t_s;
  const bool sigma_known = std::isfinite(sigma_incr) && sigma_incr > 0.0;
  store_.push(t_s, position_incr,
              sigma_known ? static_cast<float>(sigma_incr) : std::numeric_limits<float>::quiet_NaN());

  if (bins_ready_) {
    bins_.add(t_s, position_incr);
  } else if (intervals_seen_ == static_cast<int>(first_intervals_s_.size())) {
    // The frame interval from the first samples' median interval (robust to a lost frame).
    std::array<double, 32> sorted = first_intervals_s_;
    std::nth_element(sorted.begin(), sorted.begin() + 16, sorted.end());
    frame_interval_s_ = sorted[16];
    if (config_.check_residuals) {
      base_block_s_ = std::max(config_.nominal_period_s / kBlocksPerPeriod, kMinFramesPerBlock * frame_interval_s_);
    }
    bins_.reset(start_bin_length_s(config_.nominal_period_s, frame_interval_s_), first_t_s_);
    for (std::int64_t i = 0; i <= n; ++i) bins_.add(store_.t(i), store_.u(i));
    bins_ready_ = true;
  }

  if (have_active_) {
    add_to_pass(active(), n, false);
    if (store_.flag(n) == SampleFlag::rejected) store_.mark_rejected_on_arrival(n);
  }
  switch (rejections_.add(store_, n, determined_once_)) {
    case RejectionRuns::Change::started: {
      std::array<char, 160> m{};
      std::snprintf(m.data(), m.size(),
                    "the robust loss rejects the frames since t = %.1f s (%lld frames): the readout left the "
                    "fitted swing (camera knocked? pointer misread?)",
                    rejections_.run_start_s(), static_cast<long long>(rejections_.run_frames()));
      queue_event(FitEventKind::rejected_run, rejections_.run_start_s(), rejections_.run_frames(), m.data());
      break;
    }
    case RejectionRuns::Change::ended: {
      std::array<char, 160> m{};
      std::snprintf(m.data(), m.size(), "frames fit the swing again after %lld rejected from t = %.1f to %.1f s",
                    static_cast<long long>(rejections_.run_frames()), rejections_.run_start_s(),
                    rejections_.run_last_rejected_s());
      queue_event(FitEventKind::rejected_run_end, rejections_.run_start_s(), rejections_.run_frames(), m.data());
      break;
    }
    case RejectionRuns::Change::none:
      break;
  }
  if (!determined_once_ && bins_ready_ &&
      (bins_.bin_s() != bin_s_at_last_kind_check_ ||
       bins_.size() >= std::max(bins_at_last_kind_check_ + 1, static_cast<int>(1.1 * bins_at_last_kind_check_)))) {
    // The wrong kind (kind_check.hpp): what the data look like, while they fit no swing of this kind.
    bins_at_last_kind_check_ = bins_.size();
    bin_s_at_last_kind_check_ = bins_.bin_s();
    // A hint stays until a check finds another (a check on an arc of a slow swing may
    // find none for a while).
    if (const auto hint = kind_from_bins(bins_, t_s - first_t_s_, config_)) kind_hint_ = hint;
  }
  if (!have_active_ && !background().running) try_start();
  if (have_active_ && solved_) try_other_basin();
  // While the fit searches (early, or after a jump), passes run at up to kSearchBudget
  // samples per frame, so a Gauss-Newton iteration completes within a frame or a few;
  // once settled, at the configured rate.
  const bool searching = !solved_ || step_chi2_ > 1.0 || !settled_;
  run_background(searching ? std::max<std::int64_t>(kSearchBudget, config_.relinearisation_samples_per_frame)
                           : config_.relinearisation_samples_per_frame);
  if (have_active_ && !solve_active()) reset_fit();
  maybe_find_overtone();
  update_report();
  if (pending_event_count_ > 0) {  // one event per sample; the rest follow
    estimate_.event = pending_events_[0];
    std::move(pending_events_.begin() + 1, pending_events_.begin() + pending_event_count_, pending_events_.begin());
    --pending_event_count_;
  }
  return SampleOutcome::accepted;
}

void IncrementalFitter::queue_event(FitEventKind kind, double since_t_s, std::int64_t frames,
                                    std::string_view message) {
  if (pending_event_count_ == static_cast<int>(pending_events_.size())) return;  // 4 in one sample: never
  FitEvent& e = pending_events_[static_cast<std::size_t>(pending_event_count_++)];
  e.kind = kind;
  e.t_s = last_t_s_;
  e.since_t_s = since_t_s;
  e.frames = frames;
  put_text(e.message, {message});
}

void IncrementalFitter::add_to_pass(Pass& pass, std::int64_t i, bool with_compare) {
  std::array<double, kMaxParams> row;
  const double t = store_.t(i);
  const double r = store_.u(i) - pass.model.value_and_gradient(pass.x0, t, row.data());
  const auto v = pass.loss(r);
  if (v.rejected) {
    pass.sums.add_rejected(v.loss);
    store_.set_flag(i, SampleFlag::rejected);
  } else {
    pass.sums.add(row.data(), r, v.weight, v.loss);
    store_.set_flag(i, v.weight < 1.0 ? SampleFlag::downweighted : SampleFlag::used);
    pass.residuals.add(t, v.weight * r, store_.sigma(i));
  }
  if (!v.rejected || !pass.scale_from_kept) pass.scale.add(std::abs(r));
  if (with_compare) pass.compare_cost += pass.compare(r).loss;
  if (pass.field_modes > 0 && !v.rejected) {
    std::array<double, SystematicField::kMaxModes> e{};
    field_.values(store_.u(i), e);
    for (int m = 0; m < pass.field_modes; ++m) {
      const double we = v.weight * e[static_cast<std::size_t>(m)];
      for (int k = 0; k < pass.model.size(); ++k) pass.field_sum(k, m) += we * row[static_cast<std::size_t>(k)];
    }
  }
  if (pass.with_bias && !v.rejected) {
    const double d = pass.model.curvature_trace(pass.bias_covariance, row.data(), t);
    for (int k = 0; k < pass.model.size(); ++k) pass.bias_sum[k] += v.weight * d * row[static_cast<std::size_t>(k)];
  }
}

void IncrementalFitter::start_pass(Pass& pass, const FitModel& model, const ParamVector& x0) {
  pass.model = model;
  pass.x0 = x0;
  const Pass& act = active();
  const bool same =
      have_active_ && act.model.has_drift() == model.has_drift() && act.model.has_overtone() == model.has_overtone();
  // Robust weights from the residual scale of the previous pass; plain least squares
  // for the very first pass (no scale known yet).
  const double scale = have_active_ ? act.scale.robust_sigma_incr() : 0.0;
  pass.loss = RobustLossFunction(config_.loss, config_.huber_k, config_.reject_k, scale);
  pass.compare = same ? act.loss : RobustLossFunction();
  pass.comparable = same;
  pass.sums.reset(model.size());
  pass.compare_cost = 0.0;
  pass.scale.clear();
  pass.residuals.reset(first_t_s_, base_block_s_);
  pass.scale_from_kept = determined_once_;
  pass.cursor = 0;
  pass.running = true;
  pass.candidate = false;
  // The covariance of the current estimate, in this pass's parameter layout (a new
  // overtone's rows are zero: its nonlinearity is not part of Box's term here).
  pass.with_bias = have_active_ && solved_;
  if (pass.with_bias) {
    const FitModel& from = act.model;
    pass.bias_covariance.setZero(model.size(), model.size());
    for (int a = 0; a < kMaxParams; ++a) {
      for (int b = 0; b < kMaxParams; ++b) {
        const auto pa = static_cast<Param>(a);
        const auto pb = static_cast<Param>(b);
        if (model.has(pa) && model.has(pb) && from.has(pa) && from.has(pb)) {
          pass.bias_covariance(model.index(pa), model.index(pb)) = covariance_(from.index(pa), from.index(pb));
        }
      }
    }
  }
  pass.bias_sum.setZero(model.size());
  pass.field_modes = field_.modes();
  pass.field_sum.setZero();
}

void IncrementalFitter::run_background(std::int64_t budget) {
  int finished = 0;
  while (budget > 0 && background().running) {
    Pass& bg = background();
    const std::int64_t todo = std::min(budget, store_.size() - bg.cursor);
    for (std::int64_t k = 0; k < todo; ++k) add_to_pass(bg, bg.cursor++, bg.comparable);
    budget -= todo;
    if (bg.cursor == store_.size()) {
      finish_background(true);
      if (++finished >= kMaxPassesPerFrame) break;
    }
  }
}

void IncrementalFitter::finish_background(bool start_next) {
  Pass& bg = background();
  bg.running = false;
  bool accept = true;
  if (have_active_ && bg.comparable && bg.candidate) {
    // Another basin: taken if the exact cost of all samples is lower there.
    const double s2 = noise_variance();
    accept = (active().sums.loss_sum() - bg.compare_cost) / s2 +
                 0.5 * (priors_.chi_square(active().x0) - priors_.chi_square(bg.x0)) >
             kImmaterialChi2;
    if (accept) {
      determined_once_ = false;  // the estimate jumped: it qualifies again
      steady_frames_ = 0;
      mu_ = 0.0;
    }
    settled_ = false;
  } else if (have_active_ && bg.comparable) {
    // Levenberg-Marquardt gain ratio on exact costs: both passes now cover the same
    // samples, and bg's compare_cost uses the active pass's loss function.
    Pass& act = active();
    const ParamVector delta = bg.x0 - act.x0;
    const double s2 = noise_variance();
    const ParamMatrix& h = act.sums.hessian();
    const ParamVector& g = act.sums.gradient();
    const double prior_change = 0.5 * (priors_.chi_square(act.x0) - priors_.chi_square(bg.x0));
    const double predicted = (g.dot(delta) - 0.5 * delta.dot(h * delta)) / s2 + prior_change;
    const double actual = (act.sums.loss_sum() - bg.compare_cost) / s2 + prior_change;
    // The estimate is settled when a pass changes the cost by less than ~2 in chi-square
    // units (the optimum moved by about a sigma or less), taken or not.
    settled_ = std::abs(predicted) < kSettledChi2 && std::abs(actual) < kSettledChi2;
    // Data arrive while a pass runs, so x1 (the estimate when the pass started) may well
    // be worse than x0 on all the data now: that is no failure. What the test checks is
    // the linearisation: did the quadratic model of the active sums predict the change
    // of the exact cost? A faithful model (or a gain) is taken; a worse cost than
    // predicted is refused, and the next steps are damped (Levenberg-Marquardt).
    const double shortfall = predicted - actual;  // > 0: worse than predicted
    const bool faithful = shortfall <= 0.25 * std::abs(predicted) + kImmaterialChi2;
    accept = faithful || actual > kImmaterialChi2;
    if (faithful) {
      mu_ = mu_ < 3e-9 ? 0.0 : mu_ / 3.0;
      nu_ = 2.0;
    } else if (accept) {
      mu_ = std::max(mu_, 1e-6) * 2.0;  // a gain, but the model is poor here
    } else {
      mu_ = std::max(mu_, 1e-6) * nu_;
      nu_ *= 2.0;
    }
  } else {
    settled_ = false;  // a new model or the first pass: one comparison first
  }
  if (accept) {
    if (have_active_ && !bg.comparable) {
      // A larger model (the overtone joined) re-converges first: the estimate is
      // reported again once it is steady; its residuals are checked afresh.
      determined_once_ = false;
      steady_frames_ = 0;
      have_residual_check_ = false;
      chi2_failing_ = false;
      whiteness_failing_ = false;
    }
    active_ = 1 - active_;
    have_active_ = true;
    priors_ = PriorRows::from_config(active().model, config_);
  }
  if (mu_ > 1e12) {  // the search is stuck: start over from new start values
    reset_fit();
    return;
  }
  if (!start_next) return;
  if (!solve_active()) {
    reset_fit();
    return;
  }
  start_pass(background(), active().model, solved_ ? x_est_ : active().x0);
}

double IncrementalFitter::noise_variance() const {
  const Pass& act = active();
  const std::int64_t d = dof();
  if (d <= 0) return 1.0;
  // Weighted residual sum at the current estimate, from the quadratic model of the sums.
  double s = act.sums.weighted_square_sum();
  if (solved_ && step_.size() == act.model.size()) {
    s += -2.0 * step_.dot(act.sums.gradient()) + step_.dot(act.sums.hessian() * step_);
  }
  s = std::max(s, 1e-6 * act.sums.weighted_square_sum());
  return std::max(s / static_cast<double>(d), 1e-300);
}

std::int64_t IncrementalFitter::dof() const {
  return active().sums.used() - active().model.size();
}

bool IncrementalFitter::solve_active() {
  Pass& act = active();
  const int p = act.model.size();
  if (dof() <= 0) {
    solved_ = false;
    return true;
  }
  // The previous estimate, relative to this pass's x0 (the pass may have changed), gives
  // the residual variance at the estimate; without one, at x0.
  const bool previous = solved_ && x_est_.size() == p;
  step_ = previous ? ParamVector(x_est_ - act.x0) : ParamVector(ParamVector::Zero(p));
  solved_ = previous;
  const double s2 = noise_variance();
  ParamMatrix information = act.sums.hessian() / s2;
  ParamVector rhs = act.sums.gradient() / s2;
  priors_.add_information(information);
  for (int k = 0; k < priors_.count; ++k) {
    const auto& r = priors_.rows[static_cast<std::size_t>(k)];
    rhs[r.index] += (r.mean - act.x0[r.index]) / (r.sigma * r.sigma);
  }
  ParamVector step;
  if (!solve_normal_equations(information, rhs, mu_, step, &covariance_)) {
    solved_ = false;
    return true;  // not determined yet; more data will tell
  }
  step_ = step;
  x_est_ = act.x0 + step_;
  solved_ = true;
  step_chi2_ = step_.dot(information * step_);
  // Each mode of the systematic field through the same normal equations: the shift of b
  // that the pattern e_m(u) in every reading would cause (systematic_field.hpp).
  field_sigma_incr_ = 0.0;
  if (act.field_modes > 0 && act.field_modes == field_.modes()) {
    const int ib = act.model.index(Param::mean);
    double sum = 0.0;
    for (int m = 0; m < act.field_modes; ++m) {
      const double db = covariance_.row(ib).transpose().dot(act.field_sum.col(m).head(p)) / s2;
      sum += db * db;
    }
    if (std::isfinite(sum)) field_sigma_incr_ = std::sqrt(sum);
  }
  if (act.with_bias) {
    bias_ = ParamVector(-0.5 / s2 * (covariance_ * act.bias_sum));
  } else {
    bias_.reset();
  }
  const double w = x_est_[act.model.index(Param::main_omega)];
  const double lam = x_est_[act.model.index(Param::main_damping)];
  const double nyquist = std::numbers::pi / std::max(frame_interval_s_, 1e-6);
  const bool sane = x_est_.allFinite() && w > 0.0 && w < nyquist && std::abs(lam) < w;
  if (!sane) solved_ = false;
  return sane;
}

void IncrementalFitter::reset_fit() {
  have_active_ = false;
  passes_[0].running = false;
  passes_[1].running = false;
  solved_ = false;
  mu_ = 0.0;
  nu_ = 2.0;
  step_chi2_ = 0.0;
  settled_ = false;
  determined_once_ = false;
  have_previous_ = false;
  steady_frames_ = 0;
  predicted_time_s_.reset();
  restarted_ = true;
  have_residual_check_ = false;
  chi2_failing_ = false;
  whiteness_failing_ = false;
  // Retry once more bins have arrived.
  bins_at_last_try_ = bins_.size();
  bin_s_at_last_try_ = bins_.bin_s();
}

double IncrementalFitter::bin_cost(const FitModel& model, const ParamVector& x) const {
  // Bin means average the fast overtone away: the main model alone is compared, as bin
  // averages (the curvature within a 1/64-period bin is 0.1 % of the swing: more than
  // the bin mean's noise).
  std::array<double, kMaxParams> row;
  double cost = 0.0;
  for (int k = 0; k < bins_.size(); ++k) {
    const auto& b = bins_[k];
    if (b.count <= 0) continue;
    const double r = b.mean_u_incr() - model.bin_mean_and_gradient(x, b.mean_t_s(), b.var_t_s2(), row.data());
    cost += b.count * r * r;
  }
  return cost;
}

bool IncrementalFitter::polish_on_bins(const FitModel& model, ParamVector& x, double& cost) const {
  // A small Levenberg-Marquardt on the bin means (weights: counts), on fixed-capacity
  // matrices: no allocation.
  NormalEquations sums;
  std::array<double, kMaxParams> row;
  double mu = 1e-3;
  cost = bin_cost(model, x);
  for (int iteration = 0; iteration < 30; ++iteration) {
    sums.reset(model.size());
    for (int k = 0; k < bins_.size(); ++k) {
      const auto& b = bins_[k];
      if (b.count <= 0) continue;
      const double r = b.mean_u_incr() - model.bin_mean_and_gradient(x, b.mean_t_s(), b.var_t_s2(), row.data());
      sums.add(row.data(), r, b.count, 0.0);
    }
    ParamVector step;
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      if (!solve_normal_equations(sums.hessian(), sums.gradient(), mu, step, nullptr)) return false;
      const ParamVector trial = x + step;
      const double c = bin_cost(model, trial);
      if (c < cost) {
        improved = true;
        const double gain = cost - c;
        x = trial;
        cost = c;
        mu = std::max(mu / 3.0, 1e-9);
        if (gain < 1e-12 * cost) return true;
      } else {
        mu *= 4.0;
      }
    }
    if (!improved) return true;
  }
  return true;
}

void IncrementalFitter::try_other_basin() {
  // A short span has more than one least-squares minimum; the running fit follows the one
  // it started in. During the first nominal period, with every new bin, two fresh starts
  // are polished on the bin means: (44)-(47), and (47) at the nominal period. If the
  // better fits the bins better than the running estimate's basin (likewise polished),
  // a pass at it decides on the exact cost of all samples.
  if (last_t_s_ - first_t_s_ > config_.nominal_period_s || background().candidate) return;
  if (bins_.size() <= bins_at_last_basin_check_) return;
  bins_at_last_basin_check_ = bins_.size();
  const FitModel main(config_.fit_drift, false);
  std::optional<ParamVector> best;
  double best_cost = 0.0;
  const double nominal_w =
      config_.omega_prior_rad_s ? config_.omega_prior_rad_s->value : 2.0 * std::numbers::pi / config_.nominal_period_s;
  const double nominal_lam = config_.damping_prior_per_s ? config_.damping_prior_per_s->value : 0.0;
  for (auto start : {start_values(bins_, main, config_), linear_parameters(bins_, main, nominal_w, nominal_lam)}) {
    double cost = 0.0;
    if (!start || !polish_on_bins(main, *start, cost)) continue;
    if (!best || cost < best_cost) {
      best = start;
      best_cost = cost;
    }
  }
  if (!best) return;
  const FitModel& m = active().model;
  // The running estimate's basin, likewise polished on the bins, for a fair comparison
  // in chi-square units of the bin means (sum n r^2 / sigma^2).
  ParamVector here = main.convert(m, x_est_);
  double current = 0.0;
  if (!polish_on_bins(main, here, current)) return;
  if (!((current - best_cost) / noise_variance() > 2.0)) return;
  ParamVector candidate = m.convert(main, *best);
  if (m.has_overtone()) {  // keep the overtone as fitted
    for (Param p : {Param::over_cos, Param::over_sin, Param::over_damping, Param::over_omega}) {
      candidate[m.index(p)] = x_est_[m.index(p)];
    }
  }
  background().running = false;
  start_pass(background(), m, candidate);
  background().candidate = true;
}

void IncrementalFitter::try_start() {
  if (!bins_ready_ || store_.size() < kMinSamples) return;
  if (bins_.bin_s() != bin_s_at_last_try_) bins_at_last_try_ = 0;  // the bins merged
  // Retry when the bins have grown by 10 %: bounded work while the data do not swing.
  const int wanted = std::max(bins_at_last_try_ + 1, static_cast<int>(std::ceil(1.1 * bins_at_last_try_)));
  if (bins_.size() < wanted) return;
  bins_at_last_try_ = bins_.size();
  bin_s_at_last_try_ = bins_.bin_s();
  const FitModel model(config_.fit_drift, false);
  const auto x = start_values(bins_, model, config_, &start_failure_);
  if (!x) return;
  restarted_ = false;
  mu_ = 0.0;
  nu_ = 2.0;
  solved_ = false;
  priors_ = PriorRows::from_config(model, config_);
  start_pass(background(), model, *x);
}

void IncrementalFitter::maybe_find_overtone() {
  if (!config_.fit_overtone || !have_active_ || !solved_ || active().model.has_overtone()) return;
  // A settled main fit is enough: the band lies far above w, so the residual of a rough
  // main fit leaves it clean, and the overtone joins before the mean is reported.
  if (!settled_) return;
  const std::int64_t n = store_.size();
  if (n < std::max(next_overtone_search_, kFirstOvertoneSearch)) return;
  next_overtone_search_ = 2 * n;  // geometric: bounded total work if there is none
  const std::int64_t first = std::max<std::int64_t>(0, n - kOvertoneWindow);
  overtone_t_s_.clear();
  overtone_r_incr_.clear();
  const FitModel& m = active().model;
  for (std::int64_t i = first; i < n; ++i) {
    overtone_t_s_.push_back(store_.t(i));
    overtone_r_incr_.push_back(store_.u(i) - m.value(x_est_, store_.t(i)));
  }
  OvertoneSearch search;
  search.min_rad_s = config_.overtone_min_rad_s;
  search.max_rad_s = config_.overtone_max_rad_s;
  search.frame_interval_s = frame_interval_s_;
  const auto found = find_overtone(overtone_t_s_, overtone_r_incr_, search);
  if (!found) return;
  const FitModel full(config_.fit_drift, true);
  ParamVector x = full.convert(m, x_est_);
  x[full.index(Param::over_cos)] = found->cos_incr;
  x[full.index(Param::over_sin)] = found->sin_incr;
  x[full.index(Param::over_omega)] = found->omega_rad_s;
  background().running = false;
  start_pass(background(), full, x);
}

void IncrementalFitter::update_report() {
  const bool was_suspect = estimate_.state == FitState::suspect;
  const double span = store_.size() > 0 ? last_t_s_ - first_t_s_ : 0.0;
  if (!have_active_ || !solved_) {
    clear_to_acquiring(estimate_, store_.size(), invalid_, span);
    if (store_.size() < kMinSamples || !bins_ready_) {
      set_criterion(estimate_, "acquiring: %lld samples, need at least %lld", static_cast<long long>(store_.size()),
                    static_cast<long long>(kMinSamples));
    } else if (have_active_) {
      set_criterion(estimate_, "acquiring: the oscillation is not determined yet (span %.0f s)", span);
    } else if (background().running) {
      set_criterion(estimate_, "acquiring: first fit from start values (44)-(47) (span %.0f s)", span);
    } else {
      const std::string_view reason = restarted_ ? std::string_view(
                                                       "the fit left the valid range (w, lam); restarting "
                                                       "from new start values as data arrive")
                                                 : to_string(start_failure_);
      set_criterion(estimate_, "acquiring: %.*s (span %.0f s)", static_cast<int>(reason.size()), reason.data(), span);
    }
    describe_acquiring_kind();
    apply_checks(was_suspect);
    return;
  }
  Pass& act = active();
  SolvedFit f;
  f.model = &act.model;
  f.x = x_est_;
  f.covariance = covariance_;
  const double dof_d = static_cast<double>(std::max<std::int64_t>(dof(), 1));
  f.residual_rms_incr = std::sqrt(noise_variance() * dof_d / std::max(act.sums.weight_sum(), 1.0));
  f.samples_used = act.sums.used();
  f.samples_rejected = act.sums.rejected();
  f.samples_invalid = invalid_;
  f.span_s = span;
  // Steadiness: new data move the optimum by ~sigma / sqrt(N) per frame. Entering
  // "estimating" takes kSteadyFrames frames in a row that move b and w by less than
  // 0.5 sigma each (and a settled pass); staying takes less than 1 sigma per frame. A
  // fit that jumps (a short span's spurious minimum giving way) is not reported.
  const int ib = act.model.index(Param::mean);
  const int iw = act.model.index(Param::main_omega);
  double move = 0.0;
  if (have_previous_) {
    move = std::max(std::abs(x_est_[ib] - previous_mean_) / std::sqrt(covariance_(ib, ib)),
                    std::abs(x_est_[iw] - previous_omega_) / std::sqrt(covariance_(iw, iw)));
  }
  previous_mean_ = x_est_[ib];
  previous_omega_ = x_est_[iw];
  have_previous_ = true;
  const bool steady = determined_once_ ? move < kStayMove : (move < kEnterMove && settled_);
  steady_frames_ = steady ? steady_frames_ + 1 : 0;
  f.settled = determined_once_ ? steady : steady_frames_ >= kSteadyFrames;
  f.bias = bias_;
  update_checks();
  f.sigma_inflation = have_residual_check_ ? std::sqrt(residual_check_.variance_inflation) : 1.0;
  f.systematic_sigma_incr = total_systematic_incr();
  static const DeterminationLimits entering;
  static const DeterminationLimits staying = entering.relaxed(1.5);
  report(f, config_, estimate_, determined_once_ ? staying : entering);
  if (estimate_.state == FitState::acquiring) describe_acquiring_kind();
  apply_checks(was_suspect);
  determined_once_ = estimate_.state != FitState::acquiring;
  if (estimate_.state != FitState::estimating) {
    predicted_time_s_.reset();
    return;
  }
  // The target of the statistical sigma (white, as the prediction projects it) that
  // makes the total reach the target; none if the systematic part alone exceeds it.
  const double target = config_.target_mean_sigma_incr;
  const double systematic = total_systematic_incr();
  if (!(systematic < target)) {
    predicted_time_s_.reset();
    return;
  }
  const double white_target = std::sqrt(target * target - systematic * systematic) / std::max(1.0, f.sigma_inflation);
  const std::int64_t n = store_.size();
  if (!predicted_time_s_ || n >= next_prediction_) {
    next_prediction_ = n + kPredictEvery;
    TimeToTargetInput in;
    in.model = &act.model;
    in.x = x_est_;
    in.covariance = covariance_;
    in.noise_sigma_incr = std::sqrt(noise_variance());
    in.sample_rate_hz = span > 0.0 ? static_cast<double>(act.sums.used()) / span : 0.0;
    in.t_now_s = last_t_s_;
    in.target_sigma_incr = white_target;
    predicted_time_s_ = predict_time_to_target(in);
    predicted_at_s_ = last_t_s_;
  }
  if (predicted_time_s_) estimate_.time_to_target_s = std::max(0.0, *predicted_time_s_ - (last_t_s_ - predicted_at_s_));
}

void IncrementalFitter::update_checks() {
  // The active pass covers every sample (it takes each new one), at its linearisation
  // point; once the solver has settled that point is within about a sigma of the
  // estimate, and the residuals there are the model's misfit.
  if (!config_.check_residuals || !settled_) return;
  const FitModel& m = active().model;
  // The overtone rides on the residuals until it is fitted; with priors the mean comes
  // before its search (at 1024 samples), and the residuals would call that a misfit.
  // Likewise once it is found, until the pass with it has replaced the active one.
  if (config_.fit_overtone && !m.has_overtone() &&
      (next_overtone_search_ == 0 || (background().running && background().model.has_overtone()))) {
    return;
  }
  const int slow = m.size() - (m.has_overtone() ? 4 : 0);
  residual_check_ = evaluate_residuals(active().residuals, m.size(), slow);
  have_residual_check_ = true;
  if (const auto& chi2 = residual_check_.chi2_per_dof) {
    chi2_failing_ = *chi2 >= (chi2_failing_ ? kChi2Leave : 1.0) * config_.suspect_chi2_per_dof;
  }
  if (const auto& ratio = residual_check_.block_variance_ratio) {
    const double limit = config_.suspect_block_variance_ratio;
    const double growth = residual_check_.growth.value_or(0.0);
    whiteness_failing_ =
        whiteness_failing_
            ? *ratio >= kWhitenessLeave * limit && growth >= kWhitenessLeave * config_.suspect_block_growth
            : *ratio >= limit && residual_check_.block_significant && growth >= config_.suspect_block_growth;
  }
}

void IncrementalFitter::apply_checks(bool was_suspect) {
  FitChecks& c = estimate_.checks;
  c = FitChecks{};
  if (rejections_.window_frames() > 0) c.rejected_recent_fraction = rejections_.fraction();
  const bool determined = estimate_.state == FitState::estimating || estimate_.state == FitState::converged;
  if (determined && have_residual_check_) {
    c.chi2_per_dof = residual_check_.chi2_per_dof;
    c.block_variance_ratio = residual_check_.block_variance_ratio;
    if (residual_check_.block_variance_ratio) c.block_s = residual_check_.block_s;
    c.sigma_inflation = std::sqrt(residual_check_.variance_inflation);
  }
  const bool run = determined && rejections_.active();
  const bool chi2 = determined && have_residual_check_ && chi2_failing_;
  const bool white = determined && have_residual_check_ && whiteness_failing_;
  const bool doubted = determined && outside_doubt_[0] != '\0';
  if (run || chi2 || white || doubted) {
    estimate_.state = FitState::suspect;
    estimate_.time_to_target_s.reset();
    const double sigma_b = estimate_.mean_incr ? estimate_.mean_incr->sigma : 0.0;
    if (run) {
      set_criterion(estimate_,
                    "suspect: the robust loss rejects the frames since t = %.1f s (%.0f %% of the last %.0f s): the "
                    "readout left the fitted swing (camera knocked? misreads?); sigma_b %.2e incr",
                    rejections_.run_start_s(), 100.0 * rejections_.fraction(), config_.rejection_window_s, sigma_b);
    } else if (chi2) {
      set_criterion(estimate_,
                    "suspect: residuals %.2g x the readout's sigma (chi2/dof %.3g >= %.3g): the model does not fit "
                    "the data (camera drifting? a step?); sigma_b %.2e incr",
                    std::sqrt(*c.chi2_per_dof), *c.chi2_per_dof, config_.suspect_chi2_per_dof, sigma_b);
    } else if (white) {
      set_criterion(estimate_,
                    "suspect: residuals correlated beyond %.3g s: block means scatter %.3g x white noise, x%.2g per 4x "
                    "longer blocks (camera drifting? a step?); sigma_b %.2e incr (x%.2f: a lower bound)",
                    c.block_s.value_or(0.0), c.block_variance_ratio.value_or(0.0), residual_check_.growth.value_or(0.0),
                    sigma_b, c.sigma_inflation);
    } else {
      // The fit's own checks pass; the doubt is about what the readings stand for.
      set_criterion(estimate_, "suspect: %.180s; sigma_b %.2e incr", outside_doubt_.data(), sigma_b);
    }
  }
  const bool suspect = estimate_.state == FitState::suspect;
  if (suspect && !run && !suspect_announced_) {
    queue_event(FitEventKind::suspect, last_t_s_, 0, estimate_.criterion.data());
    suspect_announced_ = true;
  } else if (!suspect && suspect_announced_) {
    FitText m{};
    put_text(m, {"the checks pass again: ", estimate_.criterion_text()});
    queue_event(FitEventKind::suspect_end, last_t_s_, 0, m.data());
    suspect_announced_ = false;
  }
  (void)was_suspect;
}

void IncrementalFitter::describe_acquiring_kind() {
  if (estimate_.likely_kind || !kind_hint_) return;
  const std::string_view own(estimate_.criterion.data());
  if (own.find("swing") != std::string_view::npos) return;  // the fit's own period told it already
  // "acquiring: <what the data look like>; <the fit's own reason>"
  const FitText reason = estimate_.criterion;
  constexpr std::string_view prefix = "acquiring: ";
  const std::string_view text(reason.data());
  const std::string_view rest = text.starts_with(prefix) ? text.substr(prefix.size()) : text;
  std::array<char, 160> words{};
  describe(*kind_hint_, config_, words.data(), words.size());
  put_text(estimate_.criterion, {prefix, words.data(), "; ", rest});
  if (kind_hint_->confirmed) estimate_.likely_kind = kind_hint_->kind;
}

FitEstimate IncrementalFitter::final_summary() {
  if (!have_active_) {
    update_report();
    return estimate_;
  }
  // Re-linearise over all samples until the estimate moves by less than 1e-4 sigma.
  for (int round = 0; round < 12; ++round) {
    if (!solve_active() || !solved_) break;
    Pass& bg = background();
    start_pass(bg, active().model, x_est_);
    while (bg.cursor < store_.size()) add_to_pass(bg, bg.cursor++, bg.comparable);
    finish_background(false);
    if (!have_active_ || !solve_active() || !solved_) break;
    double move = 0.0;
    for (int k = 0; k < step_.size(); ++k) move = std::max(move, std::abs(step_[k]) / std::sqrt(covariance_(k, k)));
    if (move < 1e-4 && mu_ == 0.0) break;
  }
  if (have_active_ && !solve_active()) reset_fit();
  update_report();
  return estimate_;
}

std::optional<OscillationModel> IncrementalFitter::model() const {
  if (!have_active_ || !solved_ || estimate_.state == FitState::acquiring) return std::nullopt;
  return active().model.to_oscillation_model(x_est_);
}

std::int64_t IncrementalFitter::heap_bytes() const {
  return store_.bytes_allocated() + bins_.bytes_allocated() +
         static_cast<std::int64_t>((overtone_t_s_.capacity() + overtone_r_incr_.capacity()) * sizeof(double));
}

}  // namespace gyrod::core::fit
