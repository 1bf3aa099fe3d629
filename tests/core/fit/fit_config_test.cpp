#include "core/fit/fit_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"

namespace gyrod::core::fit {
namespace {

using ::testing::HasSubstr;

TEST(FitConfig, KindsParseAndPrintTheirNames) {
  for (const char* name : {"tape-zero", "gyro", "tracking"}) {
    EXPECT_EQ(to_string(parse_measurement_kind(name)), name);
  }
  try {
    (void)parse_measurement_kind("Gyro");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'tape-zero', 'gyro' or 'tracking'"));
  }
}

TEST(FitConfig, DefaultsFollowTheMeasurementKind) {
  const auto gyro = FitConfig::defaults_for(MeasurementKind::gyro);
  const auto tape = FitConfig::defaults_for(MeasurementKind::tape_zero);
  const auto track = FitConfig::defaults_for(MeasurementKind::tracking);
  EXPECT_TRUE(gyro.fit_overtone);
  EXPECT_FALSE(gyro.fit_drift);
  EXPECT_TRUE(tape.fit_drift);
  EXPECT_FALSE(tape.fit_overtone);
  EXPECT_TRUE(track.fit_drift);
  // Nominal periods: Table 2 (w = 0.01387, 0.0748 rad/s) and Table 3 (w2K = 9.637 rad/s).
  EXPECT_NEAR(gyro.nominal_period_s, 2 * 3.14159265 / 0.01387086, 2.0);
  EXPECT_NEAR(tape.nominal_period_s, 2 * 3.14159265 / 0.074801, 1.0);
  EXPECT_NEAR(track.nominal_period_s, 2 * 3.14159265 / 9.637, 0.01);
  for (const auto& c : {gyro, tape, track}) EXPECT_NO_THROW(validate(c));
}

TEST(FitConfig, ValidateNamesTheBadField) {
  auto expect_field = [](FitConfig c, const char* field) {
    try {
      validate(c);
      FAIL() << "accepted a bad " << field;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(field));
    }
  };
  FitConfig c = FitConfig::defaults_for(MeasurementKind::gyro);
  auto bad = c;
  bad.nominal_period_s = -1;
  expect_field(bad, "nominal_period_s");
  bad = c;
  bad.target_mean_sigma_incr = 0;
  expect_field(bad, "target_mean_sigma_incr");
  bad = c;
  bad.reject_k = bad.huber_k;
  expect_field(bad, "reject_k");
  bad = c;
  bad.omega_prior_rad_s = Prior{0.0139, 0.0};
  expect_field(bad, "omega prior sigma");
  bad = c;
  bad.damping_prior_per_s = Prior{std::nan(""), 1e-6};
  expect_field(bad, "damping prior value");
  bad = c;
  bad.overtone_max_rad_s = bad.overtone_min_rad_s;
  expect_field(bad, "overtone_max_rad_s");
  bad = c;
  bad.relinearisation_samples_per_frame = 1;
  expect_field(bad, "relinearisation_samples_per_frame");
}

}  // namespace
}  // namespace gyrod::core::fit
