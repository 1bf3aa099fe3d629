// The Monte Carlo cross-check: deterministic by seed, in agreement with the first-order
// propagation where the equations are linear over the sigmas, and telling where not.
#include "core/north/monte_carlo.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/north/north_solver.hpp"
#include "tests/core/north/paper_inputs.hpp"

namespace gyrod::core::north {
namespace {

using testing::paper_table3;

TEST(MonteCarlo, SameSeedSameNumbersOtherSeedOthers) {
  const MonteCarloOptions a{.samples = 2000, .seed = 7};
  const NorthResult r1 = solve_north(paper_table3(), a);
  const NorthResult r2 = solve_north(paper_table3(), a);
  const NorthResult r3 = solve_north(paper_table3(), {.samples = 2000, .seed = 8});
  const auto& m1 = *r1.at(OutputId::w_gon).monte_carlo;
  const auto& m2 = *r2.at(OutputId::w_gon).monte_carlo;
  const auto& m3 = *r3.at(OutputId::w_gon).monte_carlo;
  EXPECT_EQ(m1.sigma, m2.sigma);
  EXPECT_EQ(m1.mean, m2.mean);
  EXPECT_NE(m1.sigma, m3.sigma);
  EXPECT_EQ(r1.monte_carlo_samples, 2000U);
}

TEST(MonteCarlo, AgreesWithFirstOrderForThePapersInputs) {
  NorthInputs in = paper_table3();
  in.set(InputId::w1t, {0.074801, 1e-6});
  const NorthResult r = solve_north(in, {.samples = 40000, .seed = 1});
  // 40000 samples: the sigma of a sigma is 1/sqrt(2 N) = 0.35 %.
  for (std::size_t i = 0; i < kOutputCount; ++i) {
    if (!r.outputs[i]) continue;
    const auto& o = *r.outputs[i];
    ASSERT_TRUE(o.monte_carlo.has_value());
    EXPECT_NEAR(o.monte_carlo->sigma / o.sigma, 1.0, 0.015) << output_name(static_cast<OutputId>(i));
    EXPECT_NEAR(o.monte_carlo->mean, o.value, 4.0 * o.sigma / std::sqrt(40000.0))
        << output_name(static_cast<OutputId>(i));
  }
  EXPECT_EQ(r.monte_carlo_rejected, 0U);
  for (const auto& n : r.notes) EXPECT_EQ(n.find("Monte Carlo"), std::string::npos) << n;
}

TEST(MonteCarlo, DirectionsNearZeroDoNotTearApart) {
  NorthInputs in = paper_table3();
  const NorthResult nominal = solve_north(in, {.samples = 0, .seed = 1});
  // Put the target 0.0005 gon past gyro north: W ~ 0.0005, samples on both sides of 0.
  in.set(InputId::z, {nominal.at(OutputId::alpha_k_gon).value + 0.0005, 1e-3});
  const NorthResult r = solve_north(in, {.samples = 20000, .seed = 3});
  const OutputEstimate& w = r.at(OutputId::w_gon);
  EXPECT_LT(w.value, 0.001);
  EXPECT_NEAR(w.monte_carlo->sigma / w.sigma, 1.0, 0.03);
  EXPECT_TRUE(w.monte_carlo->mean < 0.01 || w.monte_carlo->mean > 399.99) << w.monte_carlo->mean;
}

TEST(MonteCarlo, FlagsWhereFirstOrderIsNotEnough) {
  // Settings only 0.02 incr apart with 5e-3 incr sigmas: C = ... / (u2 - u1) is far
  // from linear over the sigmas, and the result says so.
  NorthInputs in = paper_table3();
  in.set(InputId::u1, {0.0, 5e-3});
  in.set(InputId::u2, {0.02, 5e-3});
  in.set(InputId::alpha_s2, {307.2 - 0.003876, 1e-3});
  const NorthResult r = solve_north(in, {.samples = 20000, .seed = 1});
  bool flagged = false;
  for (const auto& n : r.notes) flagged = flagged || n.find("c_gon_per_incr: Monte Carlo sigma differs") == 0;
  EXPECT_TRUE(flagged);
}

TEST(MonteCarlo, NoSamplesNoMonteCarlo) {
  const NorthResult r = solve_north(paper_table3(), {.samples = 0, .seed = 1});
  EXPECT_FALSE(r.at(OutputId::w_gon).monte_carlo.has_value());
  EXPECT_EQ(r.monte_carlo_samples, 0U);
}

}  // namespace
}  // namespace gyrod::core::north
