// The checks of the fit against the data (docs/fitter.md, "Checks"): each
// trigger on a synthetic series that needs it (a step, a slow drift, a correlated error,
// a readout sigma that is too small, a run of rejected frames, the wrong kind), and its
// absence on clean data and on outliers the robust loss is there for.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/fit/incremental_fitter.hpp"
#include "core/fit/rejection_runs.hpp"
#include "core/fit/residual_statistics.hpp"
#include "core/fit/systematic_field.hpp"
#include "tests/core/fit/fit_test_support.hpp"

namespace gyrod::core::fit {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

/// What a run of the fitter did, frame by frame.
struct Trace {
  std::vector<FitEvent> events;
  int suspect_frames = 0;
  double first_suspect_s = -1.0;
  double last_converged_s = -1.0;
  double max_inflation = 1.0;
  double worst_converged_z = 0.0;
  std::string first_suspect_reason;
};

Trace run_with_sigma(IncrementalFitter& f, const Series& s, double sigma_incr, double truth_mean) {
  Trace trace;
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    f.add_sample(s.t_s[i], s.u_incr[i], sigma_incr);
    const FitEstimate& e = f.estimate();
    if (e.event) trace.events.push_back(*e.event);
    trace.max_inflation = std::max(trace.max_inflation, e.checks.sigma_inflation);
    if (e.state == FitState::suspect) {
      ++trace.suspect_frames;
      if (trace.first_suspect_s < 0) {
        trace.first_suspect_s = s.t_s[i];
        trace.first_suspect_reason = std::string(e.criterion_text());
      }
      EXPECT_THAT(std::string(e.criterion_text()), StartsWith("suspect: "));
      EXPECT_TRUE(e.mean_incr) << "a suspect estimate still gives its mean";
      EXPECT_FALSE(e.time_to_target_s);
    }
    if (e.state == FitState::converged) {
      trace.last_converged_s = s.t_s[i];
      trace.worst_converged_z = std::max(trace.worst_converged_z, std::abs(testing::z(*e.mean_incr, truth_mean)));
    }
  }
  return trace;
}

void expect_clean(const Trace& t, const FitEstimate& summary) {
  EXPECT_EQ(t.suspect_frames, 0) << "first at t = " << t.first_suspect_s << ": " << t.first_suspect_reason;
  EXPECT_TRUE(t.events.empty()) << (t.events.empty() ? "" : t.events.front().message_text());
  EXPECT_LT(t.max_inflation, 1.1);
  EXPECT_NE(summary.state, FitState::suspect);
  EXPECT_FALSE(summary.likely_kind);
}

TEST(FitChecks, CleanGyroAndTapeZeroPassEveryCheck) {
  {
    const Series s = make_series(testing::gyro_spec(900.0, 0.02, 31));
    IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::gyro));
    const Trace t = run_with_sigma(f, s, 0.02, OscillationModel::paper_gyro().mean_incr);
    const FitEstimate& e = f.estimate();
    ASSERT_EQ(e.state, FitState::converged);
    // Against the readout's (here: the true) sigma the residuals fit: chi2/dof ~ 1, and
    // their block means scatter as white noise would.
    ASSERT_TRUE(e.checks.chi2_per_dof);
    EXPECT_NEAR(*e.checks.chi2_per_dof, 1.0, 0.05);
    ASSERT_TRUE(e.checks.block_variance_ratio);
    EXPECT_LT(*e.checks.block_variance_ratio, 2.0);
    EXPECT_EQ(e.checks.rejected_recent_fraction, 0.0);
    expect_clean(t, f.final_summary());
  }
  {
    const Series s = make_series(testing::tape_zero_spec(300.0, 0.002, 32));
    IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::tape_zero));
    const Trace t = run_with_sigma(f, s, 0.002, OscillationModel::paper_tape_zero().mean_incr);
    EXPECT_EQ(f.estimate().state, FitState::converged);
    expect_clean(t, f.final_summary());
  }
}

TEST(FitChecks, WithoutTheReadoutSigmaOnlyTheChiSquareIsAbsent) {
  const Series s = make_series(testing::tape_zero_spec(200.0, 0.002, 33));
  IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::tape_zero));
  testing::run(f, s);  // the two-argument form: sigma unknown
  const FitEstimate& e = f.estimate();
  ASSERT_EQ(e.state, FitState::converged);
  EXPECT_FALSE(e.checks.chi2_per_dof);
  EXPECT_TRUE(e.checks.block_variance_ratio);
  ASSERT_TRUE(e.mean_sigma_stat_incr && e.mean_sigma_sys_incr);
  EXPECT_EQ(e.mean_incr->sigma, *e.mean_sigma_stat_incr);
  EXPECT_EQ(*e.mean_sigma_sys_incr, 0.0);
}

TEST(FitChecks, OutliersAndMisreadsAreNoEvent) {
  Series s = make_series(testing::gyro_spec(900.0, 0.002, 34));
  ASSERT_GT(testing::add_misreads(s, 3000, 97), 100U);
  IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::gyro));
  const Trace t = run_with_sigma(f, s, 0.002, OscillationModel::paper_gyro().mean_incr);
  const FitEstimate& e = f.estimate();
  EXPECT_GT(e.samples_rejected, 100);
  ASSERT_TRUE(e.checks.rejected_recent_fraction);
  EXPECT_GT(*e.checks.rejected_recent_fraction, 0.0);
  EXPECT_LT(*e.checks.rejected_recent_fraction, 0.05);
  EXPECT_EQ(e.state, FitState::converged);
  expect_clean(t, f.final_summary());
}

// A camera knocked by 2.5 px (0.16 incr) at mid-measurement: every later frame is
// rejected. Before these checks the state stayed "converged" with a frozen mean.
TEST(FitChecks, AStepIsARejectedRunAndTheFitIsSuspectUntilTheEnd) {
  constexpr double kKnock = 450.0;
  Series s = make_series(testing::gyro_spec(900.0, 0.002, 35));
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    if (s.t_s[i] >= kKnock) s.u_incr[i] += 0.16;
  }
  const double truth = OscillationModel::paper_gyro().mean_incr;
  IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::gyro));
  const Trace t = run_with_sigma(f, s, 0.002, truth);
  ASSERT_FALSE(t.events.empty());
  const FitEvent& run = t.events.front();
  EXPECT_EQ(run.kind, FitEventKind::rejected_run);
  EXPECT_NEAR(run.since_t_s, kKnock, 0.1);
  EXPECT_GT(run.t_s, kKnock);
  EXPECT_LT(run.t_s, kKnock + 3.0);  // within rejected_run_s (2 s) and a frame or two
  EXPECT_GE(run.frames, 10);
  EXPECT_THAT(std::string(run.message_text()), HasSubstr("rejects the frames since t = 450"));
  EXPECT_EQ(t.events.size(), 1U) << "the run never ends";
  EXPECT_LT(t.last_converged_s, kKnock + 3.0) << "never converged after the knock";
  EXPECT_THAT(t.first_suspect_reason, HasSubstr("robust loss rejects"));
  const FitEstimate summary = f.final_summary();
  EXPECT_EQ(summary.state, FitState::suspect) << summary.criterion_text();
  // The mean is the one before the knock, with its honest sigma (the frames after are
  // out of the fit), not a compromise between the two readouts.
  ASSERT_TRUE(summary.mean_incr);
  EXPECT_LT(std::abs(testing::z(*summary.mean_incr, truth)), 4.0);
  EXPECT_GT(*summary.checks.rejected_recent_fraction, 0.99);
}

// A knock early on, while the frames after it will be the majority: the robust scale is
// the kept samples' once the fit is determined, so the fit does not slide onto a
// compromise between the two readouts (it used to: z ~ 250, "converged").
TEST(FitChecks, AnEarlyStepDoesNotDragTheFitOntoACompromise) {
  constexpr double kKnock = 300.0;
  Series s = make_series(testing::gyro_spec(900.0, 0.002, 36));
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    if (s.t_s[i] >= kKnock) s.u_incr[i] += 0.16;
  }
  const double truth = OscillationModel::paper_gyro().mean_incr;
  IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::gyro));
  const Trace t = run_with_sigma(f, s, 0.002, truth);
  EXPECT_LT(t.last_converged_s, kKnock + 3.0);
  const FitEstimate summary = f.final_summary();
  EXPECT_EQ(summary.state, FitState::suspect);
  ASSERT_TRUE(summary.mean_incr);
  EXPECT_LT(std::abs(testing::z(*summary.mean_incr, truth)), 4.0);
}

// The instrument bumped (it rings down in ~6 s): a rejected run that ends; the fit is
// suspect meanwhile and converged again after.
TEST(FitChecks, ABumpIsARejectedRunThatEnds) {
  Series s = make_series(testing::gyro_spec(900.0, 0.002, 37));
  testing::add_bump(s, 500.0);
  IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::gyro));
  const Trace t = run_with_sigma(f, s, 0.002, OscillationModel::paper_gyro().mean_incr);
  ASSERT_EQ(t.events.size(), 2U);
  EXPECT_EQ(t.events[0].kind, FitEventKind::rejected_run);
  EXPECT_EQ(t.events[1].kind, FitEventKind::rejected_run_end);
  EXPECT_NEAR(t.events[0].since_t_s, 500.0, 0.5);
  EXPECT_GT(t.events[1].t_s, 505.0);
  EXPECT_LT(t.events[1].t_s, 520.0);
  EXPECT_GE(t.events[1].frames, t.events[0].frames);
  EXPECT_GT(t.suspect_frames, 0);
  EXPECT_GT(t.last_converged_s, 800.0);
  EXPECT_EQ(f.final_summary().state, FitState::converged);
}

// The camera drifts 3 px (0.19 incr) over 10 min. Over the first ~0.6 period the model
// absorbs it (nothing in the residuals can show it: the tick-referenced readout must);
// after that the residuals' block means grow with the block length, and later the
// residuals exceed the readout's sigma: suspect, never converged again.
TEST(FitChecks, ASlowDriftMakesTheFitSuspect) {
  Series s = make_series(testing::gyro_spec(900.0, 0.002, 38));
  for (std::size_t i = 0; i < s.t_s.size(); ++i) s.u_incr[i] += 0.19 * s.t_s[i] / 600.0;
  IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::gyro));
  const Trace t = run_with_sigma(f, s, 0.002, OscillationModel::paper_gyro().mean_incr);
  ASSERT_GT(t.first_suspect_s, 0.0);
  EXPECT_LT(t.first_suspect_s, 400.0);
  EXPECT_THAT(t.first_suspect_reason, HasSubstr("residuals correlated"));
  EXPECT_LT(t.last_converged_s, t.first_suspect_s);
  ASSERT_FALSE(t.events.empty());
  EXPECT_EQ(t.events.front().kind, FitEventKind::suspect);
  const FitEstimate summary = f.final_summary();
  EXPECT_EQ(summary.state, FitState::suspect);
  EXPECT_THAT(std::string(summary.criterion_text()), HasSubstr("the readout's sigma"));
  ASSERT_TRUE(summary.checks.chi2_per_dof);
  EXPECT_GT(*summary.checks.chi2_per_dof, 100.0);
  EXPECT_GT(summary.checks.sigma_inflation, 10.0);
}

// A correlated readout error (AR(1), 1e-3 incr, 2 s) on the clean readout's white noise:
// the white-noise sigma would be ~8x too small; the batch-means inflation makes it
// honest, and since the correlation is shorter than the blocks, this is noise, not a
// misfit: not suspect.
TEST(FitChecks, ACorrelatedErrorInflatesSigmaHonestly) {
  Series s = make_series(testing::gyro_spec(900.0, 2e-4, 39));
  std::mt19937_64 rng(39);
  std::normal_distribution<double> g(0.0, 1.0);
  const double rho = std::exp(-1.0 / (25.0 * 2.0));
  double e = 1e-3 * g(rng);
  for (double& u : s.u_incr) {
    e = rho * e + 1e-3 * std::sqrt(1.0 - rho * rho) * g(rng);
    u += e;
  }
  const double truth = OscillationModel::paper_gyro().mean_incr;
  IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::gyro));
  const Trace t = run_with_sigma(f, s, std::hypot(2e-4, 1e-3), truth);
  const FitEstimate summary = f.final_summary();
  EXPECT_NE(summary.state, FitState::suspect) << summary.criterion_text();
  EXPECT_GT(summary.checks.sigma_inflation, 5.0);
  ASSERT_TRUE(summary.mean_incr && summary.mean_sigma_stat_incr);
  EXPECT_NEAR(summary.mean_incr->sigma, *summary.mean_sigma_stat_incr, 1e-15);
  const double white_sigma = *summary.mean_sigma_stat_incr / summary.checks.sigma_inflation;
  EXPECT_LT(std::abs(testing::z(*summary.mean_incr, truth)), 3.0);
  // The other sigmas are inflated alike.
  EXPECT_GT(t.max_inflation, 5.0);
  EXPECT_THAT(std::string(summary.criterion_text()), HasSubstr("for correlated residuals"));
  EXPECT_GT(summary.mean_incr->sigma, 5.0 * white_sigma);
}

// The readout says 0.002 incr, the positions scatter by 0.006: the chi-square check.
TEST(FitChecks, ResidualsAboveTheReadoutSigmaMakeTheFitSuspect) {
  const Series s = make_series(testing::tape_zero_spec(200.0, 0.006, 40));
  const double truth = OscillationModel::paper_tape_zero().mean_incr;
  {
    IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::tape_zero));
    const Trace t = run_with_sigma(f, s, 0.002, truth);
    EXPECT_THAT(t.first_suspect_reason, HasSubstr("x the readout's sigma (chi2/dof"));
    ASSERT_TRUE(f.estimate().checks.chi2_per_dof);
    EXPECT_NEAR(*f.estimate().checks.chi2_per_dof, 9.0, 1.0);
    EXPECT_EQ(f.estimate().state, FitState::suspect);
    EXPECT_LT(t.last_converged_s, 0.0);
    ASSERT_FALSE(t.events.empty());
    EXPECT_EQ(t.events.front().kind, FitEventKind::suspect);
  }
  {
    IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::tape_zero));
    const Trace t = run_with_sigma(f, s, 0.006, truth);
    EXPECT_EQ(t.suspect_frames, 0);
    EXPECT_EQ(f.estimate().state, FitState::converged);
  }
}

TEST(FitChecks, TheSystematicPartAddsInQuadratureAndDecidesConvergence) {
  const Series s = make_series(testing::tape_zero_spec(200.0, 0.002, 41));
  {
    IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::tape_zero));
    f.set_systematic_sigma_incr(3e-4);
    testing::run(f, s);
    const FitEstimate& e = f.estimate();
    ASSERT_TRUE(e.mean_incr && e.mean_sigma_stat_incr && e.mean_sigma_sys_incr);
    EXPECT_EQ(*e.mean_sigma_sys_incr, 3e-4);
    EXPECT_DOUBLE_EQ(e.mean_incr->sigma, std::hypot(*e.mean_sigma_stat_incr, 3e-4));
    EXPECT_EQ(e.state, FitState::converged);
    EXPECT_THAT(std::string(e.criterion_text()), HasSubstr("systematic 3.00e-04"));
  }
  {
    // A systematic part above the target: never converged, and the reason says why.
    IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::tape_zero));
    f.set_systematic_sigma_incr(1.2e-3);
    bool ever_converged = false;
    testing::run(f, s, [&](std::size_t, const FitEstimate& e) { ever_converged |= e.state == FitState::converged; });
    EXPECT_FALSE(ever_converged);
    EXPECT_EQ(f.estimate().state, FitState::estimating);
    EXPECT_FALSE(f.estimate().time_to_target_s);
    EXPECT_THAT(std::string(f.estimate().criterion_text()), HasSubstr("its systematic part alone"));
  }
  IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::tape_zero));
  EXPECT_THROW(f.set_systematic_sigma_incr(-1e-4), InputError);
  EXPECT_THROW(f.set_systematic_sigma_incr(std::nan("")), InputError);
}

TEST(FitChecks, AnOutsideDoubtKeepsTheFitSuspectWithItsReason) {
  // Clean data through a scale nothing checked (FitFeed sets it): the fit's own checks
  // pass, and still it is not to be signed. Cleared, the same data converge.
  const Series s = make_series(testing::tape_zero_spec(200.0, 0.002, 42));
  const double truth = OscillationModel::paper_tape_zero().mean_incr;
  IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::tape_zero));
  f.set_outside_doubt("the readings' scale is unchecked");
  const Trace t = run_with_sigma(f, s, 0.002, truth);
  EXPECT_LT(t.last_converged_s, 0.0) << "converged through a doubted scale";
  EXPECT_GT(t.suspect_frames, 0);
  EXPECT_THAT(t.first_suspect_reason, StartsWith("suspect: the readings' scale is unchecked; sigma_b "));
  ASSERT_FALSE(t.events.empty());
  EXPECT_EQ(t.events.front().kind, FitEventKind::suspect);
  const FitEstimate summary = f.final_summary();
  EXPECT_EQ(summary.state, FitState::suspect);
  ASSERT_TRUE(summary.mean_incr);
  EXPECT_LT(std::abs(testing::z(*summary.mean_incr, truth)), 4.0) << "the mean is still given";

  f.set_outside_doubt({});
  f.add_sample(s.t_s.back() + 0.04, s.u_incr.back(), 0.002);
  EXPECT_EQ(f.estimate().state, FitState::converged) << f.estimate().criterion_text();
}

// The scale map's error as a field over u (systematic_field.hpp): a constant pattern is
// the map's sigma at the mean, a pure scale error is taken up by the amplitude, and a
// curved one moves b as much as the same pattern added to the readings does.
TEST(FitChecks, ASystematicFieldGoesThroughTheFitsNormalEquations) {
  const Series s = make_series(testing::tape_zero_spec(120.0, 0.002, 47));
  const double b0 = OscillationModel::paper_tape_zero().mean_incr;
  double lo = s.u_incr.front();
  double hi = lo;
  for (double u : s.u_incr) lo = std::min(lo, u), hi = std::max(hi, u);
  constexpr int kNodes = 41;
  const double step = (hi - lo) / (kNodes - 1);
  const auto field_of = [&](const std::function<double(double)>& e) {
    SystematicField field(lo, step, kNodes, 1);
    for (int k = 0; k < kNodes; ++k) field.set_value(0, k, e(field.node_incr(k)));
    return field;
  };
  const auto fitted = [&](const SystematicField& field, const std::function<double(double)>& added) {
    IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::tape_zero));
    f.set_systematic_field(field);
    for (std::size_t i = 0; i < s.t_s.size(); ++i) {
      f.add_sample(s.t_s[i], s.u_incr[i] + (added ? added(s.truth_incr[i]) : 0.0), 0.002);
    }
    const FitEstimate e = f.final_summary();
    EXPECT_TRUE(e.mean_incr && e.mean_sigma_sys_incr);
    return std::pair{e.mean_incr ? e.mean_incr->value : NAN, f.field_sigma_incr()};
  };
  // Constant: exactly its value, and it is mean_sigma_sys.
  {
    const auto [b, sigma] = fitted(field_of([](double) { return 2e-4; }), {});
    EXPECT_NEAR(sigma, 2e-4, 2e-7);
  }
  // A scale error of 1e-3 (6e-3 incr at the swing's ends) changes the amplitude, not b.
  const auto scale = [&](double u) { return 1e-3 * (u - b0); };
  {
    const auto [b, sigma] = fitted(field_of(scale), {});
    EXPECT_LT(sigma, 2e-5);
    const auto [b_scaled, unused] = fitted({}, scale);
    EXPECT_NEAR(b_scaled, b, 2e-5);
  }
  // Curved: the field's sigma is the shift of b that the same pattern in the data causes.
  const auto curved = [&](double u) { return 3e-5 * (u - b0) * (u - b0); };
  const auto [b_plain, sigma] = fitted(field_of(curved), {});
  const auto [b_curved, unused] = fitted({}, curved);
  const double shift = std::abs(b_curved - b_plain);
  EXPECT_GT(shift, 1e-4) << "the test's pattern must matter";
  EXPECT_NEAR(sigma, shift, 0.1 * shift);
  // An empty field removes it again.
  IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::tape_zero));
  f.set_systematic_field(field_of(curved));
  f.set_systematic_field({});
  testing::run(f, s);
  EXPECT_EQ(f.field_sigma_incr(), 0.0);
  ASSERT_TRUE(f.estimate().mean_sigma_sys_incr);
  EXPECT_EQ(*f.estimate().mean_sigma_sys_incr, 0.0);
}

TEST(FitChecks, ASystematicFieldChecksItsGridAndValues) {
  EXPECT_THROW(SystematicField(0.0, 0.5, 1, 1), InputError);
  EXPECT_THROW(SystematicField(0.0, 0.5, SystematicField::kMaxNodes + 1, 1), InputError);
  EXPECT_THROW(SystematicField(0.0, 0.5, 10, 0), InputError);
  EXPECT_THROW(SystematicField(0.0, 0.5, 10, SystematicField::kMaxModes + 1), InputError);
  EXPECT_THROW(SystematicField(0.0, 0.0, 10, 1), InputError);
  SystematicField field(-1.0, 0.5, 5, 2);
  EXPECT_THROW(field.set_value(2, 0, 1.0), InputError);
  EXPECT_THROW(field.set_value(0, 5, 1.0), InputError);
  EXPECT_THROW(field.set_value(0, 0, std::nan("")), InputError);
  for (int k = 0; k < 5; ++k) {
    field.set_value(0, k, field.node_incr(k));
    field.set_value(1, k, 1.0);
  }
  std::array<double, SystematicField::kMaxModes> e{};
  field.values(0.3, e);  // linear between the nodes
  EXPECT_NEAR(e[0], 0.3, 1e-12);
  EXPECT_EQ(e[1], 1.0);
  field.values(7.0, e);  // constant beyond the grid
  EXPECT_NEAR(e[0], 1.0, 1e-12);
  field.values(-9.0, e);
  EXPECT_NEAR(e[0], -1.0, 1e-12);
}

// The wrong kind: a tape swing measured as gyro, a gyro swing as tape zero, a tape
// swing as tracking. The state stays "acquiring" (the kind's model and limits do not
// fit), and the reason says what the data look like.
TEST(FitChecks, TheWrongKindIsNamed) {
  struct Case {
    SeriesSpec spec;
    MeasurementKind measured;
    MeasurementKind looks_like;
    const char* words;
  };
  const std::vector<Case> cases = {
      {testing::tape_zero_spec(300.0, 0.02, 42), MeasurementKind::gyro, MeasurementKind::tape_zero,
       "this looks like a tape-zero swing, not gyro"},
      {testing::gyro_spec(900.0, 0.02, 43), MeasurementKind::tape_zero, MeasurementKind::gyro,
       "this looks like a gyro swing, not tape-zero"},
      {testing::tape_zero_spec(200.0, 0.02, 44), MeasurementKind::tracking, MeasurementKind::tape_zero,
       "this looks like a tape-zero swing, not tracking"},
  };
  for (const Case& c : cases) {
    const Series s = make_series(c.spec);
    IncrementalFitter f(FitConfig::defaults_for(c.measured));
    testing::run(f, s, [&](std::size_t, const FitEstimate& e) { EXPECT_EQ(e.state, FitState::acquiring); });
    const FitEstimate& e = f.estimate();
    EXPECT_THAT(std::string(e.criterion_text()), HasSubstr(c.words));
    EXPECT_THAT(std::string(e.criterion_text()), StartsWith("acquiring: period "));
    EXPECT_EQ(e.likely_kind, c.looks_like);
  }
}

TEST(FitChecks, TheRightKindNeverGetsAKindHint) {
  // Early arcs of a slow swing are fitted by many periods: no hint before the data show one.
  const Series s = make_series(testing::gyro_spec(600.0, 0.02, 45));
  IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::gyro));
  testing::run(f, s, [&](std::size_t i, const FitEstimate& e) {
    EXPECT_FALSE(e.likely_kind) << "t = " << s.t_s[i] << ": " << e.criterion_text();
    EXPECT_EQ(std::string(e.criterion_text()).find("swing"), std::string::npos) << e.criterion_text();
  });
}

TEST(ResidualStatistics, WhiteNoiseGivesRatiosNearOneAndCorrelatedNoiseAbove) {
  std::mt19937_64 rng(46);
  std::normal_distribution<double> g(0.0, 1.0);
  ResidualStatistics white;
  ResidualStatistics red;
  white.reset(0.0, 1.0);
  red.reset(0.0, 1.0);
  double e = 0.0;
  const double rho = 0.9;  // per sample at 25 Hz: tau 0.4 s; the variance of a long mean x19
  for (int i = 0; i < 25 * 2000; ++i) {
    const double t = i / 25.0;
    const double w = 0.01 * g(rng);
    white.add(t, w, 0.01);
    e = rho * e + std::sqrt(1 - rho * rho) * 0.01 * g(rng);
    red.add(t, e, 0.01);
  }
  const ResidualCheck cw = evaluate_residuals(white, 0, 0);
  ASSERT_TRUE(cw.chi2_per_dof);
  EXPECT_NEAR(*cw.chi2_per_dof, 1.0, 0.02);
  for (const auto& r : cw.level_ratio) {
    ASSERT_TRUE(r);
    EXPECT_NEAR(*r, 1.0, 0.35);
  }
  EXPECT_LT(cw.variance_inflation, 1.05);
  EXPECT_FALSE(cw.block_significant);
  const ResidualCheck cr = evaluate_residuals(red, 0, 0);
  // (1 + rho) / (1 - rho) = 19 for a long mean; a 16 s block is 40 correlation times.
  ASSERT_TRUE(cr.level_ratio[2]);
  EXPECT_NEAR(*cr.level_ratio[2], 19.0, 4.0);
  EXPECT_TRUE(cr.block_significant);
  EXPECT_GT(cr.variance_inflation, 14.0);
  ASSERT_TRUE(cr.growth);
  EXPECT_LT(*cr.growth, 1.5);             // the blocks are longer than the correlation: a plateau
  EXPECT_EQ(white.blocks(2), 2000 / 16);  // 16 s blocks over 2000 s
}

TEST(ResidualStatistics, ATrendGrowsWithTheBlockLength) {
  ResidualStatistics s;
  s.reset(0.0, 1.0);
  std::mt19937_64 rng(47);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 25 * 2000; ++i) {
    const double t = i / 25.0;
    s.add(t, 0.01 * g(rng) + 0.01 * std::sin(2 * std::numbers::pi * t / 1000.0), std::nan(""));
  }
  const ResidualCheck c = evaluate_residuals(s, 0, 0);
  EXPECT_FALSE(c.chi2_per_dof);  // no sigma given
  ASSERT_TRUE(c.growth);
  EXPECT_GT(*c.growth, 3.0);
  EXPECT_TRUE(c.block_significant);
}

TEST(RejectionRuns, StartsAfterARunAndEndsWhenFramesFitAgain) {
  SampleStore store(2000);
  RejectionRuns runs;
  runs.configure(10.0, 2.0, 0.5);
  std::vector<std::pair<int, RejectionRuns::Change>> changes;
  for (int i = 0; i < 1500; ++i) {
    store.push(i / 25.0, 0.0);
    const bool rejected = (i >= 500 && i < 800) || i % 97 == 50;  // misreads, and 12 s of rejection
    if (rejected) store.mark_rejected_on_arrival(i);
    const auto c = runs.add(store, i, /*judged=*/i >= 100);
    if (c != RejectionRuns::Change::none) changes.emplace_back(i, c);
    if (i == 499) {
      EXPECT_LT(runs.fraction(), 0.05);
    }
  }
  ASSERT_EQ(changes.size(), 2U);
  EXPECT_EQ(changes[0].second, RejectionRuns::Change::started);
  EXPECT_EQ(changes[0].first, 550);  // 2 s of rejected frames in a row
  EXPECT_EQ(changes[1].second, RejectionRuns::Change::ended);
  EXPECT_GE(changes[1].first, 850);  // 2 s fitting again and the window's share below 25 %
  EXPECT_NEAR(runs.run_start_s(), 20.0, 1e-9);
  EXPECT_GE(runs.run_frames(), 300);
  EXPECT_LE(runs.window_frames(), 251);
}

TEST(RejectionRuns, NoRunStartsBeforeTheFitIsJudged) {
  SampleStore store(1000);
  RejectionRuns runs;
  runs.configure(10.0, 2.0, 0.5);
  for (int i = 0; i < 500; ++i) {
    store.push(i / 25.0, 0.0);
    store.mark_rejected_on_arrival(i);
    EXPECT_EQ(runs.add(store, i, false), RejectionRuns::Change::none);
  }
  EXPECT_FALSE(runs.active());
  store.push(20.0, 0.0);
  store.mark_rejected_on_arrival(500);
  EXPECT_EQ(runs.add(store, 500, true), RejectionRuns::Change::started);
}

}  // namespace
}  // namespace gyrod::core::fit
