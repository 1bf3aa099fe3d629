// The paper's numbers from its own inputs (an acceptance check), and its misprints
// recorded as such (NOTES.md, errata 1-3).
#include <cmath>

#include <gtest/gtest.h>

#include "core/north/angle_gon.hpp"
#include "core/north/north_solver.hpp"
#include "tests/core/north/paper_inputs.hpp"

namespace gyrod::core::north {
namespace {

using testing::paper_printed_constants;
using testing::paper_table3;

const OutputEstimate& get(const NorthResult& r, OutputId id) {
  return r.at(id);
}

double contribution_of(const OutputEstimate& o, InputId id) {
  for (const auto& c : o.budget) {
    if (c.input == id) return c.contribution;
  }
  throw std::logic_error(std::string(input_name(id)) + " not in the budget");
}

constexpr MonteCarloOptions kValuesOnly{.samples = 0, .seed = 1};

TEST(PaperValues, Table3GivesTheRecomputedConstants) {
  const NorthResult r = solve_north(paper_table3(), kValuesOnly);
  EXPECT_NEAR(get(r, OutputId::one_plus_kt_kk).value, 1.082262, 5e-7);  // (37)
  EXPECT_NEAR(get(r, OutputId::c_gon_per_incr).value, 0.17909, 5e-6);   // (39)
  EXPECT_NEAR(get(r, OutputId::c_star_gon_per_incr).value, 0.19382, 5e-6);
  EXPECT_NEAR(get(r, OutputId::one_plus_kt_kk).sigma, 3e-5, 0.5e-5);     // (55)
  EXPECT_NEAR(get(r, OutputId::c_gon_per_incr).sigma, 1.3e-3, 0.05e-3);  // (58)
}

TEST(PaperValues, PrintedConstantsAreKnownMisprints) {
  // Errata 1: (48) prints 1 + kT/kK = 1.08122 and (49) C = 0.1817; Table 3 in (37) and
  // (39) gives 1.082262 and 0.17909. The printed values are not what the equations give.
  const NorthResult r = solve_north(paper_table3(), kValuesOnly);
  EXPECT_GT(std::abs(get(r, OutputId::one_plus_kt_kk).value - 1.08122), 1e-3);
  EXPECT_GT(std::abs(get(r, OutputId::c_gon_per_incr).value - 0.1817), 2e-3);
  // Even with the printed 1.08122, Table 3's settings give C = 0.17926, not 0.1817.
  NorthInputs in = paper_table3();
  for (const InputId id : {InputId::w1, InputId::w2, InputId::w1k, InputId::w2k}) in.erase(id);
  in.set(InputId::one_plus_kt_kk, {1.08122, 3e-5});
  const NorthResult printed = solve_north(in, kValuesOnly);
  EXPECT_NEAR(get(printed, OutputId::c_gon_per_incr).value, 0.17926, 5e-6);
  // C* = (1 + kT/kK) C does not depend on the misprint: 0.19382 both ways (64).
  EXPECT_NEAR(get(printed, OutputId::c_star_gon_per_incr).value, 0.19382, 5e-6);
}

TEST(PaperValues, WeisungSigmaFromThePrintedConstants) {
  // Errata 2: C = 0.1817, kT/kK = 0.08122, u = 0.08114, t_m = 0.16707 and the sigmas of
  // section 4.1 give s_W = 1.42e-3 gon (59).
  const NorthResult r = solve_north(paper_printed_constants(), kValuesOnly);
  EXPECT_NEAR(get(r, OutputId::w_gon).sigma, 1.42e-3, 0.005e-3);
}

TEST(PaperValues, WeisungSigmaFromTable3ThroughTheWholeChain) {
  const NorthResult r = solve_north(paper_table3(), kValuesOnly);
  const OutputEstimate& w = get(r, OutputId::w_gon);
  EXPECT_NEAR(w.sigma, 1.42e-3, 0.005e-3);
  // Section 4.1: the total-station readings dominate.
  EXPECT_EQ(w.budget.at(0).input == InputId::z || w.budget.at(0).input == InputId::alpha_s, true);
  EXPECT_NEAR(contribution_of(w, InputId::z), 1e-3, 1e-12);
  EXPECT_NEAR(contribution_of(w, InputId::alpha_s), 1e-3, 1e-12);
  double sum_sq = 0.0;
  for (const auto& c : w.budget) sum_sq += c.contribution * c.contribution;
  EXPECT_NEAR(std::sqrt(sum_sq), w.sigma, 1e-15);
}

TEST(PaperValues, BetterTotalStationGivesThePapersWhatIf) {
  // "With s_Z = s_aS = 1e-4 gon, s_W would be 2.4e-4 gon": reproduced when every circle
  // reading (alpha_s1, alpha_s2 of the calibration too) has 1e-4 gon and u carries its
  // conservative sigma 1e-3 incr (t_m its least-squares 4.2e-4).
  NorthInputs in = paper_table3();
  in.set(InputId::u, {0.08114, 1e-3});
  const NorthResult r = solve_north(with_total_station_sigma(in, 1e-4), kValuesOnly);
  EXPECT_NEAR(get(r, OutputId::w_gon).sigma, 2.4e-4, 0.05e-4);
  // With the least-squares sigma of u, the better total station would give 1.5e-4 gon.
  const NorthResult ls = solve_north(with_total_station_sigma(paper_table3(), 1e-4), kValuesOnly);
  EXPECT_NEAR(get(ls, OutputId::w_gon).sigma, 1.5e-4, 0.1e-4);
}

TEST(PaperValues, TableFourSigmaOfCStarComesFromTheMeanPositionsAlone) {
  // Table 4 prints s_C* = 4e-5 gon/incr: that is what u1, u2's least-squares sigma
  // (1.4e-4 incr) gives without the circle readings; with Table 3's 1e-3 gon, 1.4e-3.
  const NorthResult r = solve_north(paper_table3(), kValuesOnly);
  EXPECT_NEAR(get(r, OutputId::c_star_gon_per_incr).sigma, 1.40e-3, 0.01e-3);
  NorthInputs in = paper_table3();
  in.set(InputId::u1, {-0.44158, 1.4e-4});
  in.set(InputId::u2, {0.58512, 1.4e-4});
  const NorthResult ls = solve_north(with_total_station_sigma(in, 0.0), kValuesOnly);
  EXPECT_NEAR(get(ls, OutputId::c_star_gon_per_incr).sigma, 4e-5, 0.5e-5);
}

TEST(PaperValues, InstrumentConstantDwe0) {
  // (60): dW_E^0 = (kT/kK) C cos(lat). The paper prints -0.0091 gon/incr (Heger's sign
  // convention) without its latitude; at Freiberg's 50.92 deg the magnitude is 0.00929.
  const NorthResult r = solve_north(paper_table3(), kValuesOnly);
  const double k = get(r, OutputId::kt_kk).value;
  const double c = get(r, OutputId::c_gon_per_incr).value;
  EXPECT_NEAR(get(r, OutputId::dwe0_gon_per_incr).value, k * c * std::cos(50.92 * kRadPerDeg), 1e-15);
  EXPECT_NEAR(get(r, OutputId::dwe0_gon_per_incr).value, 0.00929, 5e-6);
  // 0.0091 itself needs a latitude of about 51.85 deg.
  NorthInputs in = paper_table3();
  in.set(InputId::latitude_deg, {51.85, 0.0});
  EXPECT_NEAR(get(solve_north(in, kValuesOnly), OutputId::dwe0_gon_per_incr).value, 0.0091, 5e-6);
}

TEST(PaperValues, ParameterSetFromTapeTorsionAndTracking) {
  // NOTES.md: Table 2's w1T = 0.074801 rad/s with Table 3 give the consistent set
  // c4T = 0.0055952, c4 = 0.073614, c2 = 0.24175, c1 c3 = 92.49.
  NorthInputs in = paper_table3();
  in.set(InputId::w1t, {0.074801, 1e-6});
  const NorthResult r = solve_north(in, kValuesOnly);
  EXPECT_NEAR(get(r, OutputId::c4t_per_s2).value, 0.0055952, 5e-8);
  EXPECT_NEAR(get(r, OutputId::c4_per_s2).value, 0.073614, 3e-6);
  EXPECT_NEAR(get(r, OutputId::c2_per_s2).value, 0.24175, 1e-5);
  EXPECT_NEAR(get(r, OutputId::c1_per_s).value * get(r, OutputId::c3_per_s).value, 92.49, 0.005);
  // They reproduce the frequencies through (10), (11).
  const double c1c3 = get(r, OutputId::c1_per_s).value * get(r, OutputId::c3_per_s).value;
  const double c2 = get(r, OutputId::c2_per_s2).value;
  const double c4 = get(r, OutputId::c4_per_s2).value;
  const double half = (c1c3 + c2 + c4) / 2.0;
  const double root = std::sqrt(half * half - c2 * c4);
  EXPECT_NEAR(std::sqrt(half - root), 0.01384753, 1e-10);  // (10)
  EXPECT_NEAR(std::sqrt(half + root), 9.63363625, 1e-9);   // (11)
}

}  // namespace
}  // namespace gyrod::core::north
