#include "core/fit/start_values.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/fit/synthetic_series.hpp"
#include "tests/core/fit/fit_test_support.hpp"

namespace gyrod::core::fit {
namespace {

BinMeans bins_of(const Series& s, double bin_s) {
  BinMeans bins(bin_s, s.t_s.front());
  for (std::size_t i = 0; i < s.t_s.size(); ++i) bins.add(s.t_s[i], s.u_incr[i]);
  return bins;
}

TEST(StartValues, LinearPredictionOnBinMeansFindsTheGyroFrequency) {
  // 0.6 period of the Table 2 gyro set at 0.02 incr readout noise.
  const Series s = make_series(testing::gyro_spec(270.0, 0.02, 3));
  const auto cfg = FitConfig::defaults_for(MeasurementKind::gyro);
  const BinMeans bins = bins_of(s, start_bin_length_s(cfg.nominal_period_s, 0.04));
  StartFailure why = StartFailure::none;
  const auto lp = linear_prediction(bins, cfg.nominal_period_s, false, &why);
  ASSERT_TRUE(lp) << to_string(why);
  EXPECT_NEAR(lp->omega_rad_s, 0.01387086, 0.01 * 0.01387086);
  EXPECT_LT(std::abs(lp->damping_per_s), 1e-3);
  EXPECT_GT(lp->lag_bins, 1);
  const FitModel model(false, false);
  const auto x = start_values(bins, model, cfg);
  ASSERT_TRUE(x);
  EXPECT_NEAR((*x)[model.index(Param::mean)], 0.08114, 0.1);
  const double amplitude = std::hypot((*x)[model.index(Param::main_cos)], (*x)[model.index(Param::main_sin)]);
  EXPECT_NEAR(amplitude, 6.2173, 0.3);
}

TEST(StartValues, OnRawSamplesWithLagOneThePredictionFails) {
  // NOTES.md: w dt = 5.5e-4 rad per sample; the second difference drowns in the noise.
  SeriesSpec clean_grid = testing::gyro_spec(270.0, 0.02, 3);
  clean_grid.jitter_s = 0.0;
  clean_grid.drop_probability = 0.0;
  const Series g = make_series(clean_grid);
  const BinMeans bins = bins_of(g, 0.04);
  // A nominal period of 8 frames makes the lag one frame.
  const auto lp = linear_prediction(bins, 8 * 0.04, false);
  if (lp) {
    EXPECT_GT(std::abs(lp->omega_rad_s - 0.01387086), 0.5 * 0.01387086);
  }
}

TEST(StartValues, TapeZeroWithDriftAndAGap) {
  SeriesSpec spec = testing::tape_zero_spec(200.0, 0.02, 5);
  spec.gaps = {{60.0, 30.0}};  // camera unplugged for 30 s
  const Series s = make_series(spec);
  const auto cfg = FitConfig::defaults_for(MeasurementKind::tape_zero);
  const BinMeans bins = bins_of(s, start_bin_length_s(cfg.nominal_period_s, 0.04));
  const FitModel model(true, false);
  StartFailure why = StartFailure::none;
  const auto x = start_values(bins, model, cfg, &why);
  ASSERT_TRUE(x) << to_string(why);
  EXPECT_NEAR((*x)[model.index(Param::main_omega)], 0.074801, 0.02 * 0.074801);
  EXPECT_NEAR((*x)[model.index(Param::mean)], 0.16707, 0.2);
  EXPECT_NEAR((*x)[model.index(Param::drift)], -1e-4, 2e-3);
}

TEST(StartValues, PriorsReplaceTheLinearPrediction) {
  const Series s = make_series(testing::gyro_spec(60.0, 0.02, 1));  // an eighth of a period
  auto cfg = FitConfig::defaults_for(MeasurementKind::gyro);
  const BinMeans bins = bins_of(s, start_bin_length_s(cfg.nominal_period_s, 0.04));
  const FitModel model(false, false);
  const auto guess = start_values(bins, model, cfg);
  if (guess) {
    EXPECT_NE((*guess)[model.index(Param::main_omega)], 0.013871);
  }
  cfg.omega_prior_rad_s = Prior{0.013871, 1e-6};
  cfg.damping_prior_per_s = Prior{-4.5e-6, 1e-6};
  const auto x = start_values(bins, model, cfg);
  ASSERT_TRUE(x);
  EXPECT_EQ((*x)[model.index(Param::main_omega)], 0.013871);
  EXPECT_EQ((*x)[model.index(Param::main_damping)], -4.5e-6);
}

TEST(StartValues, ConstantAndTooShortInputGiveAReason) {
  BinMeans constant(1.0, 0.0);
  for (int i = 0; i < 2000; ++i) constant.add(0.04 * i, 0.25);
  StartFailure why = StartFailure::none;
  EXPECT_FALSE(linear_prediction(constant, 20.0, false, &why));
  EXPECT_EQ(why, StartFailure::singular);
  BinMeans few(1.0, 0.0);
  for (int i = 0; i < 100; ++i) few.add(0.04 * i, std::sin(0.1 * i));
  EXPECT_FALSE(linear_prediction(few, 20.0, false, &why));
  EXPECT_EQ(why, StartFailure::too_few_bins);
}

TEST(BinMeans, MergePairsKeepsEverySampleWhenFull) {
  BinMeans bins(1.0, 10.0, 8);
  double sum = 0.0;
  for (int i = 0; i < 400; ++i) {
    const double t = 10.0 + 0.1 * i;
    bins.add(t, 1.0 + i);
    sum += 1.0 + i;
  }
  EXPECT_LE(bins.size(), 8);
  EXPECT_GE(bins.bin_s(), 4.0);
  double count = 0.0;
  double total = 0.0;
  for (int k = 0; k < bins.size(); ++k) {
    count += bins[k].count;
    total += bins[k].sum_u_incr;
    if (bins[k].count > 0) {
      EXPECT_NEAR(bins[k].mean_t_s(), bins.centre_s(k), 0.5 * bins.bin_s());
    }
  }
  EXPECT_EQ(count, 400.0);
  EXPECT_DOUBLE_EQ(total, sum);
}

}  // namespace
}  // namespace gyrod::core::fit
