#include "core/fit/readings_fit.hpp"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/fit/synthetic_readings.hpp"

namespace gyrod::core::fit {
namespace {

double wrap_difference(double d) {
  d -= 400.0 * std::floor(d / 400.0);
  return d > 200.0 ? d - 400.0 : d;
}

TEST(ReadingsFit, RecoversW1kAndTheTrackingMean) {
  ReadingsSpec spec;
  spec.count = 20;
  spec.seed = 11;
  const ReadingsFit fit = fit_readings(make_readings(spec));
  ASSERT_TRUE(fit.determined) << fit.reason;
  EXPECT_EQ(fit.readings, 20u);
  EXPECT_EQ(fit.used, 20u);
  EXPECT_NEAR(fit.w1k_rad_s->value, spec.omega_rad_s, 4 * fit.w1k_rad_s->sigma);
  EXPECT_NEAR(fit.mean_gon->value, spec.mean_gon, 4 * fit.mean_gon->sigma);
  EXPECT_NEAR(fit.amplitude_gon->value, spec.amplitude_gon, 4 * fit.amplitude_gon->sigma);
  // Hand-typed: the sigma is of the order of the timing scatter times the swing's speed.
  EXPECT_GT(fit.w1k_rad_s->sigma, 1e-7);
  EXPECT_LT(fit.w1k_rad_s->sigma, 1e-4);
  EXPECT_LT(fit.mean_gon->sigma, 0.01);
}

TEST(ReadingsFit, OrderOfTheReadingsDoesNotMatter) {
  ReadingsSpec spec;
  spec.seed = 3;
  auto readings = make_readings(spec);
  const ReadingsFit in_order = fit_readings(readings);
  std::reverse(readings.begin(), readings.end());
  const ReadingsFit reversed = fit_readings(readings);
  ASSERT_TRUE(in_order.determined);
  EXPECT_EQ(in_order.w1k_rad_s->value, reversed.w1k_rad_s->value);
  EXPECT_EQ(in_order.mean_gon->value, reversed.mean_gon->value);
}

TEST(ReadingsFit, AcrossTheZeroOfTheCircle) {
  ReadingsSpec spec;
  spec.mean_gon = 399.6;  // the swing crosses 400 = 0 gon
  spec.amplitude_gon = 1.5;
  spec.seed = 5;
  const auto readings = make_readings(spec);
  ASSERT_TRUE(std::any_of(readings.begin(), readings.end(), [](const CircleReading& r) { return r.hz_gon < 1.0; }));
  const ReadingsFit fit = fit_readings(readings);
  ASSERT_TRUE(fit.determined) << fit.reason;
  EXPECT_GE(fit.mean_gon->value, 0.0);
  EXPECT_LT(fit.mean_gon->value, 400.0);
  EXPECT_NEAR(wrap_difference(fit.mean_gon->value - spec.mean_gon), 0.0, 4 * fit.mean_gon->sigma);
}

TEST(ReadingsFit, TooFewOrTooShortAreNotDetermined) {
  ReadingsSpec spec;
  spec.count = 8;
  ReadingsFit fit = fit_readings(make_readings(spec));
  EXPECT_FALSE(fit.determined);
  EXPECT_THAT(fit.reason, ::testing::HasSubstr("8 readings, need at least 12"));
  EXPECT_FALSE(fit.w1k_rad_s);
  spec.count = 16;
  spec.span_s = 200.0;
  fit = fit_readings(make_readings(spec));
  EXPECT_FALSE(fit.determined);
  EXPECT_THAT(fit.reason, ::testing::HasSubstr("the readings span"));
  EXPECT_FALSE(fit.mean_gon);
}

TEST(ReadingsFit, AMistypedReadingIsLeftOut) {
  ReadingsSpec spec;
  spec.seed = 21;
  auto readings = make_readings(spec);
  const ReadingsFit clean = fit_readings(readings);
  readings[5].hz_gon += 0.09;  // 307.1234 typed as 307.2134
  const ReadingsFit fit = fit_readings(readings);
  ASSERT_TRUE(fit.determined);
  EXPECT_EQ(fit.rejected, 1u);
  EXPECT_EQ(fit.used, readings.size() - 1);
  EXPECT_NEAR(fit.mean_gon->value, clean.mean_gon->value, 2 * clean.mean_gon->sigma);
  ReadingsFitConfig plain;
  plain.robust = false;
  const ReadingsFit kept = fit_readings(readings, plain);
  EXPECT_EQ(kept.rejected, 0u);
  EXPECT_GT(kept.residual_rms_gon.value_or(0.0), 2 * fit.residual_rms_gon.value_or(1.0));
}

TEST(ReadingsFit, BadInputIsAnError) {
  std::vector<CircleReading> readings = {{0.0, 307.1}, {10.0, 307.2}, {10.0, 307.3}};
  EXPECT_THROW((void)fit_readings(readings), InputError);
  readings = {{0.0, 400.0}};
  EXPECT_THROW((void)fit_readings(readings), InputError);
  readings = {{NAN, 1.0}};
  EXPECT_THROW((void)fit_readings(readings), InputError);
  EXPECT_FALSE(fit_readings({}).determined);
}

}  // namespace
}  // namespace gyrod::core::fit
