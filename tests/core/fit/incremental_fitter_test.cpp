#include "core/fit/incremental_fitter.hpp"

#include <cmath>
#include <limits>
#include <span>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/fit/batch_fit.hpp"
#include "tests/core/fit/fit_test_support.hpp"

namespace gyrod::core::fit {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::z;

TEST(IncrementalFitter, StatesProgressAndNoMeanIsGivenBeforeTheDataDetermineIt) {
  const SeriesSpec spec = testing::gyro_spec(900.0, 0.02, 21);
  const Series s = make_series(spec);
  const auto cfg = FitConfig::defaults_for(MeasurementKind::gyro);
  IncrementalFitter f(cfg);
  FitState previous = FitState::acquiring;
  double worst_z = 0.0;
  double first_mean_s = -1.0;
  double converged_s = -1.0;
  testing::run(f, s, [&](std::size_t i, const FitEstimate& e) {
    EXPECT_GE(static_cast<int>(e.state), static_cast<int>(previous)) << "state went back at t = " << s.t_s[i];
    previous = e.state;
    EXPECT_THAT(std::string(e.criterion_text()), StartsWith(std::string(to_string(e.state)) + ":"));
    switch (e.state) {
      case FitState::acquiring:
        EXPECT_FALSE(e.mean_incr);
        EXPECT_FALSE(e.omega_rad_s);
        EXPECT_FALSE(e.time_to_target_s);
        break;
      case FitState::estimating:
        ASSERT_TRUE(e.mean_incr);
        EXPECT_GT(e.mean_incr->sigma, cfg.target_mean_sigma_incr);
        break;
      case FitState::converged:
        ASSERT_TRUE(e.mean_incr);
        EXPECT_LE(e.mean_incr->sigma, cfg.target_mean_sigma_incr);
        EXPECT_EQ(e.time_to_target_s, 0.0);
        if (converged_s < 0) converged_s = s.t_s[i];
        break;
      case FitState::suspect:
        ADD_FAILURE() << "clean data became suspect at t = " << s.t_s[i] << ": " << e.criterion_text();
        break;
    }
    if (e.mean_incr) {
      if (first_mean_s < 0) first_mean_s = s.t_s[i];
      worst_z = std::max(worst_z, std::abs(z(*e.mean_incr, spec.signal.mean_incr)));
    }
  });
  // Never a confident wrong mean: every running mean of the run within 4.5 sigma.
  EXPECT_LT(worst_z, 4.5);
  // The mean appears between a quarter and half a period, converges before one period.
  const double period = 2 * 3.14159265 / spec.signal.main.omega_rad_s;
  EXPECT_GT(first_mean_s, 0.1 * period);
  EXPECT_LT(first_mean_s, 0.5 * period);
  EXPECT_GT(converged_s, 0.5 * period);
  EXPECT_LT(converged_s, 1.0 * period);
  const FitEstimate& e = f.estimate();
  EXPECT_EQ(e.state, FitState::converged);
  EXPECT_LT(std::abs(z(*e.omega_rad_s, spec.signal.main.omega_rad_s)), 4.0);
  EXPECT_LT(std::abs(z(*e.amplitude_incr, spec.signal.main.amplitude_incr)), 4.0);
  ASSERT_TRUE(e.overtone);
  EXPECT_LT(std::abs(z(e.overtone->omega_rad_s, spec.signal.overtone.omega_rad_s)), 4.0);
  EXPECT_EQ(e.samples_used, static_cast<std::int64_t>(s.t_s.size()) - e.samples_rejected);
  EXPECT_NEAR(e.span_s, s.t_s.back(), 1e-9);
}

// Compares every reported parameter of the running estimate with a batch fit.
double max_difference_in_sigma(const FitEstimate& inc, const FitEstimate& bat) {
  double worst = 0.0;
  auto cmp = [&](const std::optional<ParameterEstimate>& a, const std::optional<ParameterEstimate>& b) {
    EXPECT_EQ(a.has_value(), b.has_value());
    if (a && b) worst = std::max(worst, std::abs(a->value - b->value) / b->sigma);
  };
  cmp(inc.mean_incr, bat.mean_incr);
  cmp(inc.omega_rad_s, bat.omega_rad_s);
  cmp(inc.amplitude_incr, bat.amplitude_incr);
  cmp(inc.damping_per_s, bat.damping_per_s);
  cmp(inc.phase_rad, bat.phase_rad);
  cmp(inc.drift_incr_per_s, bat.drift_incr_per_s);
  if (inc.mean_incr && bat.mean_incr) {
    EXPECT_NEAR(inc.mean_incr->sigma / bat.mean_incr->sigma, 1.0, 0.01);
  }
  return worst;
}

TEST(IncrementalFitter, EqualsTheBatchFitAtEveryFrameAfterConvergence) {
  // Tape zero (drift on), every frame for 8 s after convergence, then every 25th.
  const SeriesSpec spec = testing::tape_zero_spec(160.0, 0.01, 22);
  const Series s = make_series(spec);
  const auto cfg = FitConfig::defaults_for(MeasurementKind::tape_zero);
  IncrementalFitter f(cfg);
  std::optional<BatchFitResult> batch;
  double converged_s = -1.0;
  double worst = 0.0;
  int compared = 0;
  testing::run(f, s, [&](std::size_t i, const FitEstimate& e) {
    if (e.state != FitState::converged) return;
    if (converged_s < 0) converged_s = s.t_s[i];
    if (s.t_s[i] > converged_s + 8.0 && i % 25 != 0) return;
    const std::span<const double> t(s.t_s.data(), i + 1);
    const std::span<const double> u(s.u_incr.data(), i + 1);
    batch = batch ? refit_batch(t, u, cfg, batch->model, batch->x) : fit_batch(t, u, cfg);
    ASSERT_TRUE(batch->estimate.mean_incr) << batch->estimate.criterion_text();
    worst = std::max(worst, max_difference_in_sigma(e, batch->estimate));
    ++compared;
  });
  ASSERT_GT(converged_s, 0.0);
  EXPECT_GT(compared, 200);
  EXPECT_LE(worst, 0.1) << "after convergence at t = " << converged_s << " s";
}

TEST(IncrementalFitter, EqualsTheBatchFitAfterConvergenceOnTheGyroSet) {
  const SeriesSpec spec = testing::gyro_spec(600.0, 0.02, 23);
  const Series s = make_series(spec);
  const auto cfg = FitConfig::defaults_for(MeasurementKind::gyro);
  IncrementalFitter f(cfg);
  double worst = 0.0;
  int compared = 0;
  testing::run(f, s, [&](std::size_t i, const FitEstimate& e) {
    if (e.state != FitState::converged || i % 2000 != 0) return;
    const auto b =
        fit_batch(std::span<const double>(s.t_s.data(), i + 1), std::span<const double>(s.u_incr.data(), i + 1), cfg);
    worst = std::max(worst, max_difference_in_sigma(e, b.estimate));
    ++compared;
  });
  EXPECT_GE(compared, 2);
  EXPECT_LE(worst, 0.1);
  // The end-of-run summary is the batch optimum.
  const FitEstimate summary = f.final_summary();
  const auto b = fit_batch(s.t_s, s.u_incr, cfg);
  EXPECT_LE(max_difference_in_sigma(summary, b.estimate), 0.01);
  EXPECT_EQ(summary.samples_rejected, b.estimate.samples_rejected);
}

TEST(IncrementalFitter, RobustToMisreadsAndABump) {
  const SeriesSpec spec = testing::gyro_spec(700.0, 0.02, 24);
  Series s = make_series(spec);
  const std::size_t misreads = testing::add_misreads(s, 40, 89);
  testing::add_bump(s, 400.0);
  IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::gyro));
  double worst_z = 0.0;
  testing::run(f, s, [&](std::size_t, const FitEstimate& e) {
    if (e.mean_incr) worst_z = std::max(worst_z, std::abs(z(*e.mean_incr, spec.signal.mean_incr)));
  });
  const FitEstimate& e = f.estimate();
  ASSERT_TRUE(e.mean_incr);
  EXPECT_LT(worst_z, 5.0);
  EXPECT_GE(e.samples_rejected, static_cast<std::int64_t>(misreads));
  EXPECT_LE(e.samples_rejected, static_cast<std::int64_t>(misreads) + 150);  // + the bump
  EXPECT_NEAR(*e.residual_rms_incr, spec.noise_incr, 0.1 * spec.noise_incr);
  std::int64_t flagged = 0;
  for (std::int64_t i = 0; i < f.samples().size(); ++i) flagged += f.samples().flag(i) == SampleFlag::rejected;
  EXPECT_NEAR(static_cast<double>(flagged), static_cast<double>(e.samples_rejected), 5.0);
}

TEST(IncrementalFitter, InvalidSamplesAreCountedAndIgnored) {
  const Series s = make_series(testing::tape_zero_spec(150.0, 0.02, 25));
  const auto cfg = FitConfig::defaults_for(MeasurementKind::tape_zero);
  IncrementalFitter clean(cfg);
  IncrementalFitter dirty(cfg);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    clean.add_sample(s.t_s[i], s.u_incr[i]);
    if (i % 500 == 7) {
      EXPECT_EQ(dirty.add_sample(s.t_s[i], nan), SampleOutcome::not_finite);
      EXPECT_EQ(dirty.add_sample(nan, 0.0), SampleOutcome::not_finite);
      EXPECT_EQ(dirty.add_sample(s.t_s[i], std::numeric_limits<double>::infinity()), SampleOutcome::not_finite);
    }
    EXPECT_EQ(dirty.add_sample(s.t_s[i], s.u_incr[i]), SampleOutcome::accepted);
    if (i % 500 == 9) {
      EXPECT_EQ(dirty.add_sample(s.t_s[i], 0.0), SampleOutcome::time_not_increasing);
    }
    if (i % 500 == 11) {
      EXPECT_EQ(dirty.add_sample(s.t_s[i] - 1.0, 0.0), SampleOutcome::time_not_increasing);
    }
  }
  const std::int64_t blocks = static_cast<std::int64_t>((s.t_s.size() - 1) / 500 + 1);
  EXPECT_EQ(dirty.estimate().samples_invalid, 5 * blocks);
  ASSERT_TRUE(clean.estimate().mean_incr);
  ASSERT_TRUE(dirty.estimate().mean_incr);
  EXPECT_EQ(dirty.estimate().mean_incr->value, clean.estimate().mean_incr->value);
  EXPECT_EQ(dirty.estimate().samples_used, clean.estimate().samples_used);
}

TEST(IncrementalFitter, ConstantPointerNeverGivesAMean) {
  for (const double noise : {0.0, 0.02}) {
    SeriesSpec spec = testing::gyro_spec(300.0, noise, 26);
    spec.signal = OscillationModel{};
    spec.signal.mean_incr = 0.4;
    const Series s = make_series(spec);
    IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::gyro));
    testing::run(f, s, [&](std::size_t i, const FitEstimate& e) {
      ASSERT_EQ(e.state, FitState::acquiring) << "t = " << s.t_s[i] << ": " << e.criterion_text();
      EXPECT_FALSE(e.mean_incr);
      EXPECT_FALSE(e.omega_rad_s);
    });
    EXPECT_EQ(f.estimate().samples_used, static_cast<std::int64_t>(s.t_s.size()));
    EXPECT_FALSE(f.model());
    EXPECT_EQ(f.final_summary().state, FitState::acquiring);
  }
}

TEST(IncrementalFitter, TooFewSamplesSaySo) {
  IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::gyro));
  EXPECT_THAT(std::string(f.estimate().criterion_text()), HasSubstr("no samples"));
  for (int i = 0; i < 10; ++i) f.add_sample(0.04 * i, 1.0 + 0.01 * i);
  EXPECT_EQ(f.estimate().state, FitState::acquiring);
  EXPECT_THAT(std::string(f.estimate().criterion_text()), HasSubstr("10 samples, need at least"));
  EXPECT_FALSE(f.estimate().residual_rms_incr);
  EXPECT_EQ(f.final_summary().state, FitState::acquiring);
}

TEST(IncrementalFitter, PriorsGiveAnHonestMeanSooner) {
  const SeriesSpec spec = testing::gyro_spec(300.0, 0.002, 27);
  const Series s = make_series(spec);
  auto first_within = [&](const FitConfig& cfg, double band) {
    IncrementalFitter f(cfg);
    double settled = -1.0;
    double worst_z = 0.0;
    testing::run(f, s, [&](std::size_t i, const FitEstimate& e) {
      if (!e.mean_incr || std::abs(e.mean_incr->value - spec.signal.mean_incr) >= band)
        settled = -1.0;
      else if (settled < 0)
        settled = s.t_s[i];
      if (e.mean_incr) worst_z = std::max(worst_z, std::abs(z(*e.mean_incr, spec.signal.mean_incr)));
    });
    EXPECT_LT(worst_z, 4.5);
    return settled;
  };
  auto cfg = FitConfig::defaults_for(MeasurementKind::gyro);
  const double without = first_within(cfg, 1e-2);
  cfg.omega_prior_rad_s = Prior{spec.signal.main.omega_rad_s - 4e-8, 1e-7};
  cfg.damping_prior_per_s = Prior{spec.signal.main.damping_per_s + 3e-8, 1e-7};
  const double with = first_within(cfg, 1e-2);
  ASSERT_GT(without, 0.0);
  ASSERT_GT(with, 0.0);
  EXPECT_LT(with, 0.7 * without);
}

TEST(IncrementalFitter, ContinuesThroughALongGap) {
  SeriesSpec spec = testing::tape_zero_spec(260.0, 0.02, 28);
  spec.gaps = {{120.0, 60.0}};  // camera unplugged for a minute
  const Series s = make_series(spec);
  const auto cfg = FitConfig::defaults_for(MeasurementKind::tape_zero);
  IncrementalFitter f(cfg);
  testing::run(f, s);
  const FitEstimate& e = f.estimate();
  ASSERT_TRUE(e.mean_incr) << e.criterion_text();
  EXPECT_LT(std::abs(z(*e.mean_incr, spec.signal.mean_incr)), 4.0);
  EXPECT_LT(std::abs(z(*e.omega_rad_s, spec.signal.main.omega_rad_s)), 4.0);
  const auto b = fit_batch(s.t_s, s.u_incr, cfg);
  EXPECT_LE(max_difference_in_sigma(e, b.estimate), 0.1);
}

TEST(IncrementalFitter, TrackingFitsTheFastOscillation) {
  SeriesSpec spec = testing::gyro_spec(90.0, 0.02, 29);
  spec.signal = tracking_signal_example();
  const Series s = make_series(spec);
  IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::tracking));
  testing::run(f, s);
  const FitEstimate& e = f.estimate();
  ASSERT_TRUE(e.omega_rad_s) << e.criterion_text();
  EXPECT_LT(std::abs(z(*e.omega_rad_s, spec.signal.main.omega_rad_s)), 4.0);
  EXPECT_LT(e.omega_rad_s->sigma, 1e-3);
  EXPECT_LT(std::abs(z(*e.mean_incr, spec.signal.mean_incr)), 4.0);
  EXPECT_LT(std::abs(z(*e.drift_incr_per_s, spec.signal.drift_incr_per_s)), 4.0);
}

TEST(IncrementalFitter, PredictsTheTimeToTheTarget) {
  const SeriesSpec spec = testing::gyro_spec(700.0, 0.02, 30);
  const Series s = make_series(spec);
  IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::gyro));
  double asked_at = -1.0;
  double predicted = -1.0;
  double reached = -1.0;
  testing::run(f, s, [&](std::size_t i, const FitEstimate& e) {
    if (asked_at < 0 && e.time_to_target_s && *e.time_to_target_s > 60.0 && s.t_s[i] > 250.0) {
      asked_at = s.t_s[i];
      predicted = *e.time_to_target_s;
    }
    if (reached < 0 && e.state == FitState::converged) reached = s.t_s[i];
  });
  ASSERT_GT(asked_at, 0.0);
  ASSERT_GT(reached, asked_at);
  EXPECT_NEAR(predicted, reached - asked_at, 0.25 * (reached - asked_at));
}

TEST(IncrementalFitter, RejectsABadConfig) {
  auto cfg = FitConfig::defaults_for(MeasurementKind::gyro);
  cfg.target_mean_sigma_incr = -1.0;
  EXPECT_THROW(IncrementalFitter{cfg}, InputError);
}

TEST(SampleStore, TwentyOneBytesPerSampleGrowingInChunks) {
  SampleStore store(20000);
  const std::int64_t reserved = store.bytes_allocated();
  for (int i = 0; i < 20000; ++i) store.push(0.04 * i, 0.5 * i, 1e-3F * static_cast<float>(i % 7));
  EXPECT_EQ(store.bytes_allocated(), reserved);  // no allocation within the reserve
  // Three chunks of 8192 samples at 21 bytes, plus the chunk pointers.
  EXPECT_LE(reserved, 3 * 8192 * 21 + 1024);
  for (int i = 20000; i < 30000; ++i) store.push(0.04 * i, 0.5 * i);
  EXPECT_LE(store.bytes_allocated(), 4 * 8192 * 21 + 1024);
  EXPECT_EQ(store.u(29999), 0.5 * 29999);
  EXPECT_EQ(store.t(12345), 0.04 * 12345);
  EXPECT_EQ(store.sigma(12345), 1e-3F * static_cast<float>(12345 % 7));
  EXPECT_TRUE(std::isnan(store.sigma(29999)));  // not given: unknown
  store.set_flag(8191, SampleFlag::rejected);
  EXPECT_EQ(store.flag(8191), SampleFlag::rejected);
  EXPECT_EQ(store.flag(8192), SampleFlag::used);
  // The arrival mark survives the flags of later passes.
  store.mark_rejected_on_arrival(8192);
  store.set_flag(8192, SampleFlag::downweighted);
  EXPECT_EQ(store.flag(8192), SampleFlag::downweighted);
  EXPECT_TRUE(store.rejected_on_arrival(8192));
  EXPECT_FALSE(store.rejected_on_arrival(8191));
}

}  // namespace
}  // namespace gyrod::core::fit
