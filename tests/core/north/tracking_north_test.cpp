// The tracking north: (15) with the readings' mean alpha_s_k and the tracking's
// u_k, compared with the azimuth measurement's alpha_K in sigma.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/north/north_solver.hpp"
#include "paper_inputs.hpp"

namespace gyrod::core::north {
namespace {

using enum InputId;

TEST(TrackingNorth, IsEquation15OnTheTrackingRun) {
  NorthInputs in = testing::paper_table3();
  in.set(alpha_s_k, {307.0950, 2.0e-3});
  in.set(u_k, {0.05, 1e-3});
  const NorthResult r = solve_north(in, {.samples = 20000, .seed = 3});
  ASSERT_TRUE(r.plan.tracking_north);
  const auto value = [&r](OutputId id) {
    const OutputEstimate* o = r.find(id);
    if (o == nullptr) throw std::logic_error("missing output");
    return *o;
  };
  const double q = value(OutputId::one_plus_kt_kk).value;
  const double c = value(OutputId::c_gon_per_incr).value;
  const double expected = 307.0950 + q * c * 0.05 - (q - 1.0) * c * 0.16707;
  const OutputEstimate* tracking = r.find(OutputId::alpha_k_tracking_gon);
  ASSERT_NE(tracking, nullptr);
  EXPECT_NEAR(tracking->value, expected, 1e-12);
  const OutputEstimate* difference = r.find(OutputId::alpha_k_difference_gon);
  ASSERT_NE(difference, nullptr);
  EXPECT_NEAR(difference->value, value(OutputId::alpha_k_gon).value - tracking->value, 1e-12);
  // The tape zero's term is common to both norths: it cancels in the difference, whose
  // sigma is therefore below the root sum of squares of the two sigmas.
  const double independent = std::hypot(value(OutputId::alpha_k_gon).sigma, tracking->sigma);
  EXPECT_LT(difference->sigma, independent);
  double t_m_share = 0.0;
  for (const auto& b : difference->budget) {
    if (b.input == t_m) t_m_share = b.derivative;
  }
  EXPECT_EQ(t_m_share, 0.0);
  // First order agrees with the Monte Carlo.
  ASSERT_TRUE(difference->monte_carlo);
  EXPECT_NEAR(difference->monte_carlo->sigma, difference->sigma, 0.03 * difference->sigma);
}

TEST(TrackingNorth, WithoutTheAzimuthMeasurementItIsTheNorth) {
  NorthInputs in = testing::paper_table3();
  in.erase(u);
  in.erase(alpha_s);
  in.erase(z);
  in.set(alpha_s_k, {307.0950, 2.0e-3});
  in.set(u_k, {0.05, 1e-3});
  const NorthResult r = solve_north(in, {.samples = 0});
  EXPECT_NE(r.find(OutputId::alpha_k_tracking_gon), nullptr);
  EXPECT_EQ(r.find(OutputId::alpha_k_difference_gon), nullptr);
  EXPECT_EQ(r.find(OutputId::alpha_k_gon), nullptr);
}

TEST(TrackingNorth, PartialInputIsAnError) {
  NorthInputs in = testing::paper_table3();
  in.set(alpha_s_k, {307.0950, 2.0e-3});
  try {
    (void)plan_north(in);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("u_k is missing"));
  }
  in.set(u_k, {0.05, 1e-3});
  in.erase(t_m);
  in.erase(u);
  in.erase(alpha_s);
  in.erase(z);
  EXPECT_THROW((void)plan_north(in), InputError);
}

}  // namespace
}  // namespace gyrod::core::north
