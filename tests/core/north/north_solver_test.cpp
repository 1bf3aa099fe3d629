// Gyro north, W, E, azimuth and grid bearing: conventions, normalisation, the scale
// sign, and the budget.
#include "core/north/north_solver.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/north/angle_gon.hpp"
#include "tests/core/north/paper_inputs.hpp"

namespace gyrod::core::north {
namespace {

using enum InputId;
using testing::paper_printed_constants;
using testing::paper_table3;

constexpr MonteCarloOptions kNoMonteCarlo{.samples = 0, .seed = 1};

TEST(NorthSolver, GyroNorthIsTheSameFromBothSettings) {
  // (23): alpha_K from (15) with setting 1 equals alpha_K with setting 2.
  const NorthResult r = solve_north(paper_table3(), kNoMonteCarlo);
  const double q = r.at(OutputId::one_plus_kt_kk).value;
  const double c = r.at(OutputId::c_gon_per_incr).value;
  const double tm = 0.16707;
  const NorthInputs in = paper_table3();
  const double a1 = in.at(alpha_s1).value + q * c * in.at(u1).value - (q - 1.0) * c * tm;
  const double a2 = in.at(alpha_s2).value + q * c * in.at(u2).value - (q - 1.0) * c * tm;
  EXPECT_NEAR(a1, a2, 1e-12);
  // alpha_s of the example was chosen consistent with Table 3: alpha_K agrees to 0.1 mgon.
  EXPECT_NEAR(r.at(OutputId::alpha_k_gon).value, a1, 1e-4);
  EXPECT_NEAR(r.at(OutputId::w_gon).value, normalize_direction_gon(in.at(z).value - a1), 1e-4);
}

TEST(NorthSolver, WeisungIsZMinusGyroNorthNormalised) {
  NorthInputs in = paper_printed_constants();
  const double k = 0.08122;
  const double alpha_k = 307.0987 + 1.08122 * 0.1817 * 0.08114 - k * 0.1817 * 0.16707;  // (15)
  EXPECT_NEAR(solve_north(in, kNoMonteCarlo).at(OutputId::alpha_k_gon).value, alpha_k, 1e-12);
  EXPECT_NEAR(solve_north(in, kNoMonteCarlo).at(OutputId::w_gon).value, 42.3456 - alpha_k + 400.0, 1e-12);
  // Wrap at both ends: results are in [0, 400).
  in.set(z, {alpha_k + 400.0 - 1e-9, 1e-3});
  const double w = solve_north(in, kNoMonteCarlo).at(OutputId::w_gon).value;
  EXPECT_GE(w, 0.0);
  EXPECT_LT(w, 400.0);
  EXPECT_NEAR(normalize_difference_gon(w), 0.0, 1e-8);
  in.set(alpha_s, {-92.9013, 1e-3});  // 307.0987 - 400
  EXPECT_NEAR(solve_north(in, kNoMonteCarlo).at(OutputId::alpha_k_gon).value, alpha_k, 1e-9);
}

TEST(NorthSolver, ScaleSignMirrorsTheScale) {
  // A scale that counts against the circle, read as the mirror image: every position
  // changes sign, scale_sign = -1, and every result stays the same.
  const NorthResult plus = solve_north(paper_table3(), kNoMonteCarlo);
  NorthInputs in = paper_table3();
  in.scale_sign = -1;
  for (const InputId id : {u1, u2, u, t_m}) in.set(id, {-in.at(id).value, in.at(id).sigma});
  const NorthResult minus = solve_north(in, kNoMonteCarlo);
  for (std::size_t i = 0; i < kOutputCount; ++i) {
    ASSERT_EQ(plus.outputs[i].has_value(), minus.outputs[i].has_value());
    if (!plus.outputs[i]) continue;
    EXPECT_NEAR(plus.outputs[i]->value, minus.outputs[i]->value, 1e-12) << output_name(static_cast<OutputId>(i));
    EXPECT_NEAR(plus.outputs[i]->sigma, minus.outputs[i]->sigma, 1e-15) << output_name(static_cast<OutputId>(i));
  }
  // The unmirrored readings with the other sign move alpha_K by twice the scale terms.
  NorthInputs flipped = paper_printed_constants();
  flipped.scale_sign = -1;
  const double shift = 2.0 * (1.08122 * 0.1817 * 0.08114 - 0.08122 * 0.1817 * 0.16707);
  EXPECT_NEAR(solve_north(paper_printed_constants(), kNoMonteCarlo).at(OutputId::alpha_k_gon).value -
                  solve_north(flipped, kNoMonteCarlo).at(OutputId::alpha_k_gon).value,
              shift, 1e-12);
}

TEST(NorthSolver, InstrumentConstantFromAKnownLine) {
  NorthInputs in = paper_table3();
  const double w = solve_north(in, kNoMonteCarlo).at(OutputId::w_gon).value;
  in.set(known_azimuth_gon, {w + 0.0150, 2e-4});
  const NorthResult r = solve_north(in, kNoMonteCarlo);
  const OutputEstimate& e = r.at(OutputId::e_gon);
  EXPECT_NEAR(e.value, 0.0150, 1e-9);
  EXPECT_NEAR(e.sigma, std::hypot(r.at(OutputId::w_gon).sigma, 2e-4), 1e-12);
  EXPECT_EQ(r.find(OutputId::azimuth_gon), nullptr);  // the line's azimuth is known already

  // A known grid bearing t: E = t + gamma - W.
  NorthInputs grid = paper_table3();
  grid.set(meridian_convergence_gon, {-0.4000, 1e-4});
  grid.set(known_grid_bearing_gon, {w + 0.4150, 2e-4});
  EXPECT_NEAR(solve_north(grid, kNoMonteCarlo).at(OutputId::e_gon).value, 0.0150, 1e-9);
  // E is a difference: -0.01 gon stays -0.01, not 399.99.
  in.set(known_azimuth_gon, {w - 0.0100, 2e-4});
  EXPECT_NEAR(solve_north(in, kNoMonteCarlo).at(OutputId::e_gon).value, -0.0100, 1e-9);
}

TEST(NorthSolver, AzimuthAndGridBearingFromAnEnteredConstant) {
  NorthInputs in = paper_printed_constants();
  in.set(e_gon, {-0.0345, 5e-4});
  in.set(meridian_convergence_gon, {1.1, 1e-4});
  const NorthResult r = solve_north(in, kNoMonteCarlo);
  const OutputEstimate& w = r.at(OutputId::w_gon);
  const OutputEstimate& a = r.at(OutputId::azimuth_gon);
  const OutputEstimate& t = r.at(OutputId::grid_bearing_gon);
  EXPECT_NEAR(a.value, w.value - 0.0345, 1e-12);  // A = W + E
  EXPECT_NEAR(t.value, a.value - 1.1, 1e-12);     // t = A - gamma
  EXPECT_NEAR(a.sigma, std::hypot(w.sigma, 5e-4), 1e-15);
  EXPECT_NEAR(t.sigma, std::hypot(w.sigma, 5e-4, 1e-4), 1e-15);
  for (const auto& c : t.budget) {
    if (c.input == e_gon || c.input == meridian_convergence_gon) {
      EXPECT_NEAR(c.contribution, c.input == e_gon ? 5e-4 : 1e-4, 1e-18);
      EXPECT_EQ(c.derivative, c.input == e_gon ? 1.0 : -1.0);
    }
  }
}

TEST(NorthSolver, BudgetIsSortedAndAddsUpToTheSigma) {
  NorthInputs in = paper_table3();
  in.set(w1t, {0.074801, 1e-6});
  const NorthResult r = solve_north(in, kNoMonteCarlo);
  for (std::size_t i = 0; i < kOutputCount; ++i) {
    if (!r.outputs[i]) continue;
    const auto& o = *r.outputs[i];
    double sum_sq = 0.0;
    std::size_t given = 0;
    for (std::size_t j = 0; j < o.budget.size(); ++j) {
      sum_sq += o.budget[j].contribution * o.budget[j].contribution;
      if (j > 0) {
        EXPECT_GE(o.budget[j - 1].contribution, o.budget[j].contribution);
      }
      EXPECT_NEAR(o.budget[j].contribution, std::abs(o.budget[j].derivative) * in.at(o.budget[j].input).sigma, 1e-18);
    }
    for (const auto& q : in.quantities) given += q.has_value();
    EXPECT_EQ(o.budget.size(), given);
    EXPECT_NEAR(std::sqrt(sum_sq), o.sigma, 1e-12 * (1.0 + o.sigma)) << output_name(static_cast<OutputId>(i));
  }
  // kT/kK does not depend on the settings or the azimuth readings.
  for (const auto& c : r.at(OutputId::kt_kk).budget) {
    if (c.input == alpha_s1 || c.input == u1 || c.input == z) {
      EXPECT_EQ(c.contribution, 0.0);
    }
  }
}

TEST(NorthSolver, WhatIfTotalStationSigma) {
  const NorthInputs in = with_total_station_sigma(paper_table3(), 1e-4);
  for (const InputId id : {alpha_s1, alpha_s2, alpha_s, z}) EXPECT_EQ(in.at(id).sigma, 1e-4);
  EXPECT_EQ(in.at(u).sigma, 1.4e-4);
  EXPECT_EQ(in.at(w1).sigma, 13e-8);
}

}  // namespace
}  // namespace gyrod::core::north
