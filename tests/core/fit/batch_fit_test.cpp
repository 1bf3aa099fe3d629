#include "core/fit/batch_fit.hpp"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/fit/cramer_rao.hpp"
#include "tests/core/fit/fit_test_support.hpp"

namespace gyrod::core::fit {
namespace {

using ::testing::HasSubstr;
using testing::z;

TEST(BatchFit, PaperGyroSetAtTheCramerRaoBound) {
  const SeriesSpec spec = testing::gyro_spec(900.0, 0.02, 11);
  const Series s = make_series(spec);
  const auto cfg = FitConfig::defaults_for(MeasurementKind::gyro);
  const BatchFitResult r = fit_batch(s.t_s, s.u_incr, cfg);
  const FitEstimate& e = r.estimate;
  ASSERT_TRUE(e.mean_incr) << e.criterion_text();
  EXPECT_EQ(e.state, FitState::converged);
  const auto& truth = spec.signal;
  EXPECT_LT(std::abs(z(*e.mean_incr, truth.mean_incr)), 4.0);
  EXPECT_LT(std::abs(z(*e.omega_rad_s, truth.main.omega_rad_s)), 4.0);
  EXPECT_LT(std::abs(z(*e.amplitude_incr, truth.main.amplitude_incr)), 4.0);
  EXPECT_LT(std::abs(z(*e.damping_per_s, truth.main.damping_per_s)), 4.0);
  EXPECT_LT(std::abs(z(*e.phase_rad, truth.main.phase_rad)), 4.0);
  // The reported sigma is the Cramer-Rao bound (the noise is white and Gaussian).
  const auto crb = cramer_rao_bound(truth, s.t_s, spec.noise_incr, cfg);
  ASSERT_TRUE(crb);
  EXPECT_NEAR(e.mean_incr->sigma / crb->sigma_mean_incr, 1.0, 0.05);
  EXPECT_NEAR(e.omega_rad_s->sigma / crb->sigma_omega_rad_s, 1.0, 0.05);
  EXPECT_NEAR(*e.residual_rms_incr, spec.noise_incr, 0.05 * spec.noise_incr);
  EXPECT_EQ(e.samples_used + e.samples_rejected, static_cast<std::int64_t>(s.t_s.size()));
  EXPECT_LE(e.samples_rejected, 2);
}

TEST(BatchFit, FindsAndFitsTheOvertone) {
  const SeriesSpec spec = testing::gyro_spec(600.0, 0.02, 12);
  const Series s = make_series(spec);
  const BatchFitResult r = fit_batch(s.t_s, s.u_incr, FitConfig::defaults_for(MeasurementKind::gyro));
  ASSERT_TRUE(r.model.has_overtone());
  ASSERT_TRUE(r.estimate.overtone);
  const OvertoneEstimate& o = *r.estimate.overtone;
  EXPECT_LT(std::abs(z(o.omega_rad_s, spec.signal.overtone.omega_rad_s)), 4.0);
  EXPECT_LT(std::abs(z(o.amplitude_incr, spec.signal.overtone.amplitude_incr)), 4.0);
  EXPECT_LT(std::abs(z(o.damping_per_s, spec.signal.overtone.damping_per_s)), 4.0);
  EXPECT_LT(o.omega_rad_s.sigma, 1e-3);
  // Switched off, or absent from the signal: no overtone.
  auto off = FitConfig::defaults_for(MeasurementKind::gyro);
  off.fit_overtone = false;
  EXPECT_FALSE(fit_batch(s.t_s, s.u_incr, off).estimate.overtone);
  SeriesSpec plain = spec;
  plain.signal.overtone.amplitude_incr = 0.0;
  const Series p = make_series(plain);
  EXPECT_FALSE(fit_batch(p.t_s, p.u_incr, FitConfig::defaults_for(MeasurementKind::gyro)).model.has_overtone());
}

TEST(BatchFit, TapeZeroDriftIsFittedAndMattersForTheMean) {
  const SeriesSpec spec = testing::tape_zero_spec(240.0, 0.02, 13);
  const Series s = make_series(spec);
  const auto with = fit_batch(s.t_s, s.u_incr, FitConfig::defaults_for(MeasurementKind::tape_zero));
  ASSERT_TRUE(with.estimate.drift_incr_per_s) << with.estimate.criterion_text();
  EXPECT_LT(std::abs(z(*with.estimate.drift_incr_per_s, spec.signal.drift_incr_per_s)), 4.0);
  EXPECT_LT(std::abs(z(*with.estimate.mean_incr, spec.signal.mean_incr)), 4.0);
  auto cfg = FitConfig::defaults_for(MeasurementKind::tape_zero);
  cfg.fit_drift = false;
  const auto without = fit_batch(s.t_s, s.u_incr, cfg);
  ASSERT_TRUE(without.estimate.mean_incr);
  EXPECT_FALSE(without.estimate.drift_incr_per_s);
  // Ignoring a drift of 0.024 incr over the run biases b by many sigma.
  EXPECT_GT(std::abs(z(*without.estimate.mean_incr, spec.signal.mean_incr)), 5.0);
}

TEST(BatchFit, UsesTheRealTimestampsThroughGapsAndJitter) {
  SeriesSpec spec = testing::gyro_spec(700.0, 0.02, 14);
  spec.jitter_s = 0.012;  // 0.3 frame
  spec.drop_probability = 0.2;
  spec.gaps = {{200.0, 90.0}, {450.0, 20.0}};
  const Series s = make_series(spec);
  const auto r = fit_batch(s.t_s, s.u_incr, FitConfig::defaults_for(MeasurementKind::gyro));
  ASSERT_TRUE(r.estimate.mean_incr) << r.estimate.criterion_text();
  EXPECT_LT(std::abs(z(*r.estimate.mean_incr, spec.signal.mean_incr)), 4.0);
  EXPECT_LT(std::abs(z(*r.estimate.omega_rad_s, spec.signal.main.omega_rad_s)), 4.0);
  // Frame counting (t = n dt) instead of the timestamps would be far off.
  std::vector<double> counted(s.t_s.size());
  for (std::size_t i = 0; i < counted.size(); ++i) counted[i] = 0.04 * static_cast<double>(i);
  const auto wrong = fit_batch(counted, s.u_incr, FitConfig::defaults_for(MeasurementKind::gyro));
  if (wrong.estimate.omega_rad_s) {
    EXPECT_GT(std::abs(z(*wrong.estimate.omega_rad_s, spec.signal.main.omega_rad_s)), 10.0);
  }
}

TEST(BatchFit, PriorsSharpenAShortRun) {
  const SeriesSpec spec = testing::gyro_spec(150.0, 0.02, 15);
  const Series s = make_series(spec);
  const auto plain = fit_batch(s.t_s, s.u_incr, FitConfig::defaults_for(MeasurementKind::gyro));
  auto cfg = FitConfig::defaults_for(MeasurementKind::gyro);
  cfg.omega_prior_rad_s = Prior{spec.signal.main.omega_rad_s + 1e-7, 1e-6};
  cfg.damping_prior_per_s = Prior{spec.signal.main.damping_per_s - 1e-7, 1e-6};
  const auto with = fit_batch(s.t_s, s.u_incr, cfg);
  ASSERT_TRUE(with.estimate.mean_incr) << with.estimate.criterion_text();
  EXPECT_LT(std::abs(z(*with.estimate.mean_incr, spec.signal.mean_incr)), 4.0);
  EXPECT_LE(with.estimate.omega_rad_s->sigma, 1e-6);
  // Without priors, a third of a period leaves b far less certain (or undetermined).
  if (plain.estimate.mean_incr) {
    EXPECT_GT(plain.estimate.mean_incr->sigma, 5.0 * with.estimate.mean_incr->sigma);
  }
}

TEST(BatchFit, RobustLossRejectsMisreadsAndABump) {
  SeriesSpec spec = testing::gyro_spec(600.0, 0.02, 16);
  Series s = make_series(spec);
  const std::size_t misreads = testing::add_misreads(s, 50, 97);  // 1 %
  testing::add_bump(s, 300.0);
  const auto cfg = FitConfig::defaults_for(MeasurementKind::gyro);
  const auto r = fit_batch(s.t_s, s.u_incr, cfg);
  ASSERT_TRUE(r.estimate.mean_incr) << r.estimate.criterion_text();
  EXPECT_GE(r.estimate.samples_rejected, static_cast<std::int64_t>(misreads));
  EXPECT_LT(std::abs(z(*r.estimate.mean_incr, spec.signal.mean_incr)), 4.0);
  EXPECT_LT(std::abs(z(*r.estimate.omega_rad_s, spec.signal.main.omega_rad_s)), 4.0);
  EXPECT_NEAR(*r.estimate.residual_rms_incr, spec.noise_incr, 0.1 * spec.noise_incr);
  std::size_t flagged = 0;
  for (const SampleFlag f : r.flags) flagged += f == SampleFlag::rejected ? 1 : 0;
  EXPECT_EQ(static_cast<std::int64_t>(flagged), r.estimate.samples_rejected);
  // Plain least squares on the same data: the residual RMS and sigma blow up.
  auto plain = cfg;
  plain.loss = RobustLoss::none;
  const auto ls = fit_batch(s.t_s, s.u_incr, plain);
  ASSERT_TRUE(ls.estimate.mean_incr);
  EXPECT_EQ(ls.estimate.samples_rejected, 0);
  EXPECT_GT(ls.estimate.mean_incr->sigma, 2.0 * r.estimate.mean_incr->sigma);
}

TEST(BatchFit, DegenerateInputGivesReasonsNotNumbers) {
  const auto cfg = FitConfig::defaults_for(MeasurementKind::gyro);
  // Too few samples.
  const std::vector<double> t3 = {0.0, 0.04, 0.08};
  const std::vector<double> u3 = {1.0, 1.1, 1.2};
  auto few = fit_batch(t3, u3, cfg);
  EXPECT_EQ(few.estimate.state, FitState::acquiring);
  EXPECT_FALSE(few.estimate.mean_incr);
  EXPECT_THAT(std::string(few.estimate.criterion_text()), HasSubstr("need at least"));
  // A constant pointer (the gyro clamped): no oscillation, no mean.
  std::vector<double> t(5000);
  std::vector<double> u(5000, 0.3);
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = 0.04 * static_cast<double>(i);
  const auto constant = fit_batch(t, u, cfg);
  EXPECT_EQ(constant.estimate.state, FitState::acquiring);
  EXPECT_FALSE(constant.estimate.mean_incr);
  EXPECT_FALSE(constant.estimate.omega_rad_s);
  // NaN samples are skipped and flagged; the rest is fitted.
  Series s = make_series(testing::gyro_spec(600.0, 0.02, 17));
  s.u_incr[10] = std::numeric_limits<double>::quiet_NaN();
  s.t_s[20] = std::numeric_limits<double>::quiet_NaN();
  s.u_incr[30] = std::numeric_limits<double>::infinity();
  const auto nan = fit_batch(s.t_s, s.u_incr, cfg);
  EXPECT_TRUE(nan.estimate.mean_incr);
  EXPECT_EQ(nan.estimate.samples_invalid, 3);
  EXPECT_EQ(nan.flags[10], SampleFlag::invalid);
  EXPECT_EQ(nan.flags[20], SampleFlag::invalid);
  EXPECT_EQ(nan.flags[30], SampleFlag::invalid);
  EXPECT_EQ(nan.flags[11], SampleFlag::used);
}

TEST(BatchFit, MalformedInputThrowsNamingTheProblem) {
  const auto cfg = FitConfig::defaults_for(MeasurementKind::gyro);
  const std::vector<double> t = {0.0, 0.04, 0.04, 0.12};
  const std::vector<double> u = {0.0, 0.1, 0.2, 0.3};
  try {
    (void)fit_batch(t, u, cfg);
    FAIL() << "accepted a repeated time";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("t_s[2]"));
    EXPECT_THAT(e.what(), HasSubstr("times must increase"));
  }
  const std::vector<double> short_u = {0.0, 0.1};
  EXPECT_THROW((void)fit_batch(t, short_u, cfg), InputError);
  auto bad = cfg;
  bad.huber_k = 0.0;
  EXPECT_THROW((void)fit_batch(t, u, bad), InputError);
}

TEST(BatchFit, RefitFromTheSolutionStaysThere) {
  const Series s = make_series(testing::gyro_spec(600.0, 0.02, 18));
  const auto cfg = FitConfig::defaults_for(MeasurementKind::gyro);
  const auto r = fit_batch(s.t_s, s.u_incr, cfg);
  ASSERT_TRUE(r.estimate.mean_incr);
  const auto again = refit_batch(s.t_s, s.u_incr, cfg, r.model, r.x);
  ASSERT_TRUE(again.estimate.mean_incr);
  EXPECT_LT(std::abs(again.estimate.mean_incr->value - r.estimate.mean_incr->value),
            1e-3 * r.estimate.mean_incr->sigma);
  EXPECT_LT(std::abs(again.estimate.omega_rad_s->value - r.estimate.omega_rad_s->value),
            1e-3 * r.estimate.omega_rad_s->sigma);
}

}  // namespace
}  // namespace gyrod::core::fit
