#pragma once
// The live fit: one sample in per frame, a running estimate out per frame, with work and
// memory per frame bounded however long the measurement runs (docs/fitter.md).
//
// Scheme. Every sample is stored (21 bytes). The estimate is one Gauss-Newton step from
// a linearisation point x0, solved from moment sums (NormalEquations) that grow by one
// sample per frame. In the background a second set of sums is built at a newer point
// x1 = the current estimate, a bounded number of stored samples per frame; when it has
// caught up with the newest sample it replaces the first if the quadratic model
// predicted the exact cost at x1 (a Levenberg-Marquardt test on the exact costs of both
// points), and the next pass starts. The running estimate is therefore the least-squares
// optimum of all data so far up to the (tiny, second-order) error of a step from a
// recent x0, and it agrees with a batch fit of the same data. Start values come from the
// linear prediction (44)-(47) on bin means (or from the priors), rechecked against other
// basins during the first period; the overtone is found in the residual spectrum once
// the main fit has settled, then fitted jointly.
//
// Checks (docs/fitter.md, "Checks"). The passes also accumulate the residuals' chi-square
// against the readout's sigma and their block means (batch means: correlated residuals
// inflate the sigmas honestly); the arrivals the robust loss rejects are watched for
// runs. A failed check makes the state "suspect", with the reason, and runs and suspect
// states are events (FitEstimate::event).

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "core/fit/bin_means.hpp"
#include "core/fit/fit_config.hpp"
#include "core/fit/fit_estimate.hpp"
#include "core/fit/fit_model.hpp"
#include "core/fit/kind_check.hpp"
#include "core/fit/least_squares.hpp"
#include "core/fit/normal_equations.hpp"
#include "core/fit/rejection_runs.hpp"
#include "core/fit/residual_statistics.hpp"
#include "core/fit/robust_loss.hpp"
#include "core/fit/sample_store.hpp"
#include "core/fit/start_values.hpp"
#include "core/fit/systematic_field.hpp"
#include "core/oscillation_model.hpp"

namespace gyrod::core::fit {

/// What became of one sample (an expected per-frame outcome, not an error).
enum class SampleOutcome {
  accepted,
  not_finite,           ///< t or u is NaN or infinite: ignored, counted as invalid
  time_not_increasing,  ///< t is not after the previous sample's: ignored, counted as invalid
};

class IncrementalFitter {
 public:
  /// Throws InputError (naming the field) if the config is invalid.
  explicit IncrementalFitter(const FitConfig& config);

  /// t from the real timestamps (seconds, increasing; gaps and jitter are normal);
  /// `sigma_incr`: the readout's 1-sigma of this position, NaN (or absent, or <= 0) when
  /// not known. It does not weight the fit; the residual check compares with it.
  SampleOutcome add_sample(double t_s, double position_incr,
                           double sigma_incr = std::numeric_limits<double>::quiet_NaN());

  /// The systematic part of sigma_b from outside the fit (the readout's scale-map
  /// uncertainty at the mean, ...), in incr, from the next estimate on. Throws
  /// InputError unless finite and >= 0.
  void set_systematic_sigma_incr(double sigma_incr);

  /// The readings' systematic error as a field over u (the scale map's modes,
  /// systematic_field.hpp): from the next pass on, each mode goes through the fit's normal
  /// equations and sigma_b's systematic part is the hypot of set_systematic_sigma_incr's
  /// term and the field's. An empty field removes it. Copies; allocates nothing.
  void set_systematic_field(const SystematicField& field);
  /// A doubt from outside the fit: the readings come through something nothing checked
  /// (a scale the ticks could not confirm, ...), so no fit of them, however good, is to be
  /// signed. While set, a determined estimate is "suspect" with this reason (never
  /// "converged"), from the next estimate on; an empty text clears it. Copies into fixed
  /// storage (truncated); allocates nothing.
  void set_outside_doubt(std::string_view reason);
  /// The field's part of sigma_b at the last estimate (0 without a field).
  [[nodiscard]] double field_sigma_incr() const { return field_sigma_incr_; }

  /// The running estimate after the last sample.
  [[nodiscard]] const FitEstimate& estimate() const { return estimate_; }

  /// The end-of-measurement summary: re-linearises over all samples until the estimate
  /// stops moving (the batch optimum), then reports. Costs a few passes over the data
  /// (~10 ms per hour of 25 fps samples); the running estimate is updated too.
  FitEstimate final_summary();

  /// The fitted signal, once the oscillation is determined.
  [[nodiscard]] std::optional<OscillationModel> model() const;

  /// The residual statistics behind the checks (the last settled pass's), for diagnostics.
  [[nodiscard]] const ResidualCheck& residual_check() const { return residual_check_; }

  [[nodiscard]] const FitConfig& config() const { return config_; }
  [[nodiscard]] const SampleStore& samples() const { return store_; }
  /// Bytes held by the fitter beyond its own object (sample chunks, bins, buffers).
  [[nodiscard]] std::int64_t heap_bytes() const;

 private:
  /// One linearisation pass: moment sums of the stored samples at x0.
  struct Pass {
    FitModel model;
    ParamVector x0;
    RobustLossFunction loss;     ///< weights of this pass
    RobustLossFunction compare;  ///< the active pass's loss: costs comparable across passes
    NormalEquations sums;
    double compare_cost = 0.0;
    ResidualScaleHistogram scale;
    std::int64_t cursor = 0;
    bool running = false;
    bool comparable = false;  ///< same model as the active pass: the gain-ratio test applies
    bool candidate = false;   ///< fresh start values (another basin?): taken only if the cost is lower
    /// The residual scale for the next pass from the samples this one keeps: once the fit
    /// is determined, a majority of rejected frames (a camera knocked early) must not
    /// drag the robust loss onto a compromise between two readouts.
    bool scale_from_kept = false;
    // Box's second-order bias: sum w J tr(C H_i) with C the covariance at the pass start.
    bool with_bias = false;
    ParamMatrix bias_covariance;
    ParamVector bias_sum;
    ResidualStatistics residuals;  ///< chi-square and block means at x0 (the checks)
    // The systematic field's modes through this pass: sum w J e_m(u) per mode m.
    int field_modes = 0;
    Eigen::Matrix<double, kMaxParams, SystematicField::kMaxModes> field_sum;
  };

  void add_to_pass(Pass& pass, std::int64_t i, bool with_compare);
  void start_pass(Pass& pass, const FitModel& model, const ParamVector& x0);
  void run_background(std::int64_t budget);
  void finish_background(bool start_next);
  Pass& background() { return passes_[static_cast<std::size_t>(1 - active_)]; }
  Pass& active() { return passes_[static_cast<std::size_t>(active_)]; }
  [[nodiscard]] const Pass& active() const { return passes_[static_cast<std::size_t>(active_)]; }
  bool solve_active();
  void try_start();
  void try_other_basin();
  bool polish_on_bins(const FitModel& model, ParamVector& x, double& cost) const;
  [[nodiscard]] double bin_cost(const FitModel& model, const ParamVector& x) const;
  void maybe_find_overtone();
  void update_report();
  void update_checks();
  void apply_checks(bool was_suspect);
  void describe_acquiring_kind();
  void queue_event(FitEventKind kind, double since_t_s, std::int64_t frames, std::string_view message);
  void reset_fit();
  [[nodiscard]] double noise_variance() const;
  [[nodiscard]] std::int64_t dof() const;

  FitConfig config_;
  SampleStore store_;
  BinMeans bins_;
  bool bins_ready_ = false;
  std::array<double, 32> first_intervals_s_{};
  int intervals_seen_ = 0;
  double frame_interval_s_ = 0.0;
  double first_t_s_ = 0.0;
  double last_t_s_ = 0.0;
  std::int64_t invalid_ = 0;

  // Active pass (estimate source) and background pass, swapped by index.
  std::array<Pass, 2> passes_;
  int active_ = 0;
  bool have_active_ = false;
  double mu_ = 0.0;  ///< Levenberg-Marquardt damping of the reported step
  double nu_ = 2.0;
  double step_chi2_ = 0.0;
  bool settled_ = false;          ///< the last pass changed the cost by < 2 (chi-square units)
  bool determined_once_ = false;  ///< the last report was not "acquiring"
  bool have_previous_ = false;    ///< previous frame's b and w, for the steadiness test
  double previous_mean_ = 0.0;
  double previous_omega_ = 0.0;
  int steady_frames_ = 0;  ///< (x_est - x0)^T M (x_est - x0): how far the step reaches

  PriorRows priors_;
  ParamVector step_;  ///< x_est - x0 of the active pass
  ParamVector x_est_;
  ParamMatrix covariance_;           ///< of x_est, undamped
  std::optional<ParamVector> bias_;  ///< Box's estimate of the least-squares bias of x_est
  bool solved_ = false;

  int bins_at_last_try_ = 0;
  int bins_at_last_basin_check_ = 0;
  double bin_s_at_last_try_ = 0.0;
  StartFailure start_failure_ = StartFailure::too_few_bins;
  bool restarted_ = false;  ///< the last fit was abandoned (out of range)
  std::int64_t next_overtone_search_ = 0;
  std::vector<double> overtone_t_s_;  ///< reserved buffers of the overtone search
  std::vector<double> overtone_r_incr_;

  std::int64_t next_prediction_ = 0;
  std::optional<double> predicted_time_s_;
  double predicted_at_s_ = 0.0;

  // Checks (docs/fitter.md, "Checks").
  double base_block_s_ = 0.0;  ///< shortest block of the batch means; 0: not checked
  ResidualCheck residual_check_;
  bool have_residual_check_ = false;
  bool chi2_failing_ = false;
  bool whiteness_failing_ = false;
  RejectionRuns rejections_;
  bool suspect_announced_ = false;  ///< a "suspect" event went out (not for a rejected run alone)
  FitText outside_doubt_{};         ///< set_outside_doubt's reason; empty: none
  double systematic_sigma_incr_ = 0.0;
  SystematicField field_;
  double field_sigma_incr_ = 0.0;
  [[nodiscard]] double total_systematic_incr() const { return std::hypot(systematic_sigma_incr_, field_sigma_incr_); }
  std::optional<KindHint> kind_hint_;
  int bins_at_last_kind_check_ = 0;
  double bin_s_at_last_kind_check_ = 0.0;
  std::array<FitEvent, 4> pending_events_{};
  int pending_event_count_ = 0;

  FitEstimate estimate_;
};

}  // namespace gyrod::core::fit
