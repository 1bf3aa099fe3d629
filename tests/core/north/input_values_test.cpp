// Bad values, each on its own and through the equations: an InputError naming the
// field, never a number.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "tests/core/north/expect_input_error.hpp"
#include "tests/core/north/paper_inputs.hpp"

namespace gyrod::core::north {
namespace {

using testing::expect_input_error;
using testing::paper_printed_constants;
using testing::paper_table3;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

NorthInputs with(NorthInputs in, InputId id, Quantity q) {
  in.set(id, q);
  return in;
}

TEST(InputValues, PaperInputsAreAccepted) {
  EXPECT_NO_THROW((void)solve_north(paper_table3(), {.samples = 0, .seed = 1}));
  EXPECT_NO_THROW((void)solve_north(paper_printed_constants(), {.samples = 0, .seed = 1}));
}

TEST(InputValues, NegativeSigmaIsRejectedForEveryInput) {
  const NorthInputs base = paper_table3();
  for (std::size_t i = 0; i < kInputCount; ++i) {
    const auto id = static_cast<InputId>(i);
    if (!base.has(id)) continue;
    expect_input_error(with(base, id, {base.at(id).value, -1e-6}), {std::string(input_name(id)), "negative"});
  }
}

TEST(InputValues, NotANumberOrInfiniteIsRejected) {
  const NorthInputs base = paper_table3();
  expect_input_error(with(base, InputId::w1, {kNaN, 1e-7}), {"w1", "finite"});
  expect_input_error(with(base, InputId::u2, {0.5, kNaN}), {"u2", "sigma", "finite"});
  expect_input_error(with(base, InputId::z, {kInf, 1e-3}), {"z", "finite"});
  expect_input_error(with(base, InputId::latitude_deg, {kNaN, 0.0}), {"latitude_deg"});
}

TEST(InputValues, FrequenciesMustBePositive) {
  const NorthInputs base = paper_table3();
  expect_input_error(with(base, InputId::w2k, {0.0, 1e-7}), {"w2k", "positive"});
  expect_input_error(with(base, InputId::w1, {-0.0138, 1e-7}), {"w1", "positive"});
  expect_input_error(with(base, InputId::w1t, {-0.07, 1e-6}), {"w1t"});
}

TEST(InputValues, KnownConstantsMustBePhysical) {
  const NorthInputs base = paper_printed_constants();
  expect_input_error(with(base, InputId::one_plus_kt_kk, {0.98, 3e-5}), {"one_plus_kt_kk", "kT/kK < 0"});
  expect_input_error(with(base, InputId::c_gon_per_incr, {-0.18, 1e-3}), {"c_gon_per_incr", "scale_sign"});
  expect_input_error(with(base, InputId::c_gon_per_incr, {0.0, 1e-3}), {"c_gon_per_incr"});
}

TEST(InputValues, LatitudeAndScaleSign) {
  expect_input_error(with(paper_table3(), InputId::latitude_deg, {90.0, 0.0}), {"latitude_deg", "90"});
  expect_input_error(with(paper_table3(), InputId::latitude_deg, {-123.0, 0.0}), {"latitude_deg"});
  NorthInputs in = paper_table3();
  in.scale_sign = 2;
  expect_input_error(in, {"scale_sign", "+1", "-1"});
  in.scale_sign = std::nullopt;
  expect_input_error(in, {"scale_sign", "missing"});
  NorthInputs no_latitude = paper_table3();
  no_latitude.erase(InputId::latitude_deg);
  expect_input_error(no_latitude, {"latitude_deg", "missing"});
}

TEST(InputValues, EqualMeanPositionsOrSettings) {
  const NorthInputs base = paper_table3();
  expect_input_error(with(base, InputId::u2, {-0.44158, 1e-3}), {"u1", "u2", "equal"});
  expect_input_error(with(base, InputId::alpha_s2, {307.2, 1e-3}), {"alpha_s1", "alpha_s2"});
  // 307.2 and -92.8 gon are the same direction.
  expect_input_error(with(base, InputId::alpha_s2, {-92.8, 1e-3}), {"alpha_s1", "alpha_s2"});
}

TEST(InputValues, FrequenciesGivingNegativeKtKk) {
  // Tracking frequencies swapped with the free ones: w1k w2k > w1 w2.
  NorthInputs in = paper_table3();
  const Quantity w1 = in.at(InputId::w1);
  const Quantity w2 = in.at(InputId::w2);
  in.set(InputId::w1, in.at(InputId::w1k));
  in.set(InputId::w2, in.at(InputId::w2k));
  in.set(InputId::w1k, w1);
  in.set(InputId::w2k, w2);
  expect_input_error(in, {"w1", "w2", "w1k", "w2k", "kT/kK", "< 0"});
  // (33): a pendulum frequency so large that c4 <= c4T.
  NorthInputs torsion = paper_table3();
  torsion.erase(InputId::w1k);
  torsion.erase(InputId::w2k);
  torsion.set(InputId::w1t, {0.074801, 1e-6});
  torsion.set(InputId::w2t, {2.0, 1e-5});
  expect_input_error(torsion, {"w1t", "w2t", "c4"});
}

TEST(InputValues, SettingsThatContradictTheScaleSign) {
  NorthInputs in = paper_table3();
  in.scale_sign = -1;
  expect_input_error(in, {"scale_sign", "alpha_s1", "u1", "swapped"});
}

}  // namespace
}  // namespace gyrod::core::north
