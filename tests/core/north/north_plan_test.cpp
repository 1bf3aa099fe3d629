// Partial and ambiguous measurement sets (docs/north.md): what is computed, what is
// omitted, and what is an error naming the missing field.
#include "core/north/north_plan.hpp"

#include <gtest/gtest.h>

#include "tests/core/north/expect_input_error.hpp"
#include "tests/core/north/paper_inputs.hpp"

namespace gyrod::core::north {
namespace {

using enum InputId;
using testing::expect_input_error;
using testing::paper_printed_constants;
using testing::paper_table3;

NorthInputs without(NorthInputs in, std::initializer_list<InputId> ids) {
  for (const InputId id : ids) in.erase(id);
  return in;
}

bool has_note(const NorthPlan& plan, const std::string& words) {
  for (const auto& n : plan.notes) {
    if (n.find(words) != std::string::npos) return true;
  }
  return false;
}

TEST(NorthPlan, FullCalibrationAndAzimuth) {
  const NorthPlan plan = plan_north(paper_table3());
  EXPECT_EQ(plan.kt_kk, KtKkSource::tracking);
  EXPECT_EQ(plan.c, CSource::settings);
  EXPECT_EQ(plan.parameter_set, ParameterSetSource::none);
  EXPECT_TRUE(plan.gyro_north);
  EXPECT_TRUE(plan.weisung);
  EXPECT_EQ(plan.e, ESource::none);
  EXPECT_TRUE(plan.notes.empty());
}

TEST(NorthPlan, CalibrationOnlyOmitsTheAzimuth) {
  const NorthInputs in = without(paper_table3(), {t_m, u, alpha_s, z});
  const NorthResult r = solve_north(in, {.samples = 0, .seed = 1});
  EXPECT_FALSE(r.plan.gyro_north);
  EXPECT_EQ(r.find(OutputId::w_gon), nullptr);
  EXPECT_EQ(r.find(OutputId::alpha_k_gon), nullptr);
  EXPECT_NE(r.find(OutputId::c_gon_per_incr), nullptr);
  EXPECT_NE(r.find(OutputId::dwe0_gon_per_incr), nullptr);
  EXPECT_TRUE(has_note(r.plan, "W omitted"));
}

TEST(NorthPlan, GyroNorthWithoutTarget) {
  const NorthResult r = solve_north(without(paper_table3(), {z}), {.samples = 0, .seed = 1});
  EXPECT_NE(r.find(OutputId::alpha_k_gon), nullptr);
  EXPECT_EQ(r.find(OutputId::w_gon), nullptr);
  EXPECT_TRUE(has_note(r.plan, "z not given"));
}

TEST(NorthPlan, PartialGroupsNameWhatIsMissing) {
  expect_input_error(without(paper_table3(), {w2k}), {"w2k is missing", "(37)"});
  expect_input_error(without(paper_table3(), {w1, w1k}), {"w1 and w1k are missing"});
  expect_input_error(without(paper_table3(), {w1, w2, w1k, w2k}), {"no 1 + kT/kK", "one_plus_kt_kk"});
  expect_input_error(without(paper_table3(), {u2}), {"u2 is missing", "(24)"});
  expect_input_error(without(paper_table3(), {alpha_s1, alpha_s2, u1, u2}), {"no scale factor C", "c_gon_per_incr"});
  expect_input_error(without(paper_table3(), {t_m}), {"t_m is missing", "(15)"});
  expect_input_error(without(paper_table3(), {t_m, u, alpha_s}), {"z is given", "t_m, u and alpha_s"});
  NorthInputs torsion = without(paper_table3(), {w2k});
  torsion.set(w1t, {0.074801, 1e-6});
  torsion.set(w2t, {0.49168, 1e-5});
  expect_input_error(torsion, {"w2k is missing"});
}

TEST(NorthPlan, FrequenciesAndConstantsTogetherAreAmbiguous) {
  NorthInputs in = paper_table3();
  in.set(one_plus_kt_kk, {1.08122, 3e-5});
  expect_input_error(in, {"ambiguous", "one_plus_kt_kk", "w1k"});
  NorthInputs c = paper_table3();
  c.set(c_gon_per_incr, {0.1817, 1.3e-3});
  expect_input_error(c, {"ambiguous", "c_gon_per_incr", "alpha_s1"});
  NorthInputs e = paper_table3();
  e.set(e_gon, {0.01, 1e-3});
  e.set(known_azimuth_gon, {135.0, 1e-3});
  expect_input_error(e, {"ambiguous", "e_gon", "known_azimuth_gon"});
}

TEST(NorthPlan, KnownConstantsThenOneSettingPairOrOneFrequencySet) {
  // 1 + kT/kK known, C from new settings (38); or C known, 1 + kT/kK from tracking (37).
  NorthInputs q_known = without(paper_table3(), {w1, w2, w1k, w2k});
  q_known.set(one_plus_kt_kk, {1.082262, 3e-5});
  EXPECT_EQ(plan_north(q_known).kt_kk, KtKkSource::given);
  EXPECT_EQ(plan_north(q_known).c, CSource::settings);
  NorthInputs c_known = without(paper_table3(), {alpha_s1, alpha_s2, u1, u2});
  c_known.set(c_gon_per_incr, {0.17909, 1.3e-3});
  EXPECT_EQ(plan_north(c_known).kt_kk, KtKkSource::tracking);
  EXPECT_EQ(plan_north(c_known).c, CSource::given);
}

TEST(NorthPlan, UnusedExtrasAreNotedNotRejected) {
  NorthInputs in = paper_printed_constants();
  in.set(w1, {0.01384753, 13e-8});  // the daemon exports every measured frequency
  in.set(w1t, {0.074801, 1e-6});
  in.set(alpha_s1, {307.2, 1e-3});
  in.set(meridian_convergence_gon, {0.3, 1e-4});
  const NorthPlan plan = plan_north(in);
  EXPECT_TRUE(has_note(plan, "w1 and w1t not used"));
  EXPECT_TRUE(has_note(plan, "alpha_s1 not used"));
  EXPECT_TRUE(has_note(plan, "meridian_convergence_gon not used"));
  NorthInputs e = without(paper_table3(), {z});
  e.set(e_gon, {0.01, 1e-3});
  EXPECT_TRUE(has_note(plan_north(e), "e_gon not used"));
  NorthInputs w2t_only = paper_table3();
  w2t_only.set(w2t, {0.49168, 1e-5});
  EXPECT_TRUE(has_note(plan_north(w2t_only), "w2t not used"));
}

TEST(NorthPlan, InstrumentConstantAndGridBearing) {
  NorthInputs in = paper_table3();
  in.set(e_gon, {0.0123, 5e-4});
  NorthPlan plan = plan_north(in);
  EXPECT_EQ(plan.e, ESource::entered);
  EXPECT_TRUE(plan.azimuth);
  EXPECT_FALSE(plan.grid_bearing);
  in.set(meridian_convergence_gon, {0.3, 1e-4});
  EXPECT_TRUE(plan_north(in).grid_bearing);

  NorthInputs line = paper_table3();
  line.set(known_grid_bearing_gon, {134.9, 2e-4});
  expect_input_error(line, {"known_grid_bearing_gon", "meridian_convergence_gon"});
  line.set(meridian_convergence_gon, {0.3, 1e-4});
  plan = plan_north(line);
  EXPECT_EQ(plan.e, ESource::known_grid_bearing);
  EXPECT_FALSE(plan.azimuth);
  expect_input_error(without(line, {z}), {"known_grid_bearing_gon", "no W"});
}

TEST(NorthPlan, TorsionPathAndCrossCheck) {
  NorthInputs in = without(paper_table3(), {w1k, w2k});
  in.set(w1t, {0.074801, 1e-6});
  in.set(w2t, {0.49168, 1e-5});
  NorthPlan plan = plan_north(in);
  EXPECT_EQ(plan.kt_kk, KtKkSource::torsion);
  EXPECT_EQ(plan.parameter_set, ParameterSetSource::torsion);
  EXPECT_FALSE(plan.torsion_cross_check);
  in.set(w1k, {0.01330603, 13e-8});
  in.set(w2k, {9.63713452, 13e-8});
  plan = plan_north(in);
  EXPECT_EQ(plan.kt_kk, KtKkSource::tracking);
  EXPECT_TRUE(plan.torsion_cross_check);
  EXPECT_TRUE(has_note(plan, "cross-check"));
}

}  // namespace
}  // namespace gyrod::core::north
