// The exact Jacobian (automatic differentiation) against central differences, for every
// result and every input of each path through the equations; and the closed forms that
// correct the paper's printed partial derivatives (errata 3).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <unsupported/Eigen/NumericalDiff>

#include "core/north/angle_gon.hpp"
#include "core/north/linear_propagation.hpp"
#include "core/north/north_solver.hpp"
#include "tests/core/north/paper_inputs.hpp"

namespace gyrod::core::north {
namespace {

using testing::paper_printed_constants;
using testing::paper_table3;

constexpr std::size_t at(InputId id) {
  return static_cast<std::size_t>(id);
}
constexpr std::size_t at(OutputId id) {
  return static_cast<std::size_t>(id);
}

// The chain as Eigen's NumericalDiff wants it: the present inputs in, every result the
// plan gives out (angles unwrapped around the point, so a step cannot cross 0 / 400).
struct Chain {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };

  NorthPlan plan;
  int sign = 1;
  InputValues<double> base{};
  std::vector<std::size_t> inputs_used;
  std::vector<std::size_t> outputs_given;
  OutputValues<double> centre;

  [[nodiscard]] int inputs() const { return static_cast<int>(inputs_used.size()); }
  [[nodiscard]] int values() const { return static_cast<int>(outputs_given.size()); }
  int operator()(const Eigen::VectorXd& v, Eigen::VectorXd& f) const {
    InputValues<double> x = base;
    for (std::size_t j = 0; j < inputs_used.size(); ++j) x[inputs_used[j]] = v(static_cast<Eigen::Index>(j));
    const OutputValues<double> y = evaluate_north(plan, sign, x);
    for (std::size_t i = 0; i < outputs_given.size(); ++i) {
      const std::size_t o = outputs_given[i];
      const bool angle = output_kind(static_cast<OutputId>(o)) != OutputKind::value;
      f(static_cast<Eigen::Index>(i)) = angle ? *centre[o] + normalize_difference_gon(*y[o] - *centre[o]) : *y[o];
    }
    return 0;
  }
};

void expect_jacobian_matches_central_differences(const NorthInputs& in, std::size_t expected_outputs) {
  Chain chain;
  chain.plan = plan_north(in);
  chain.sign = *in.scale_sign;
  chain.base = in.values();
  for (std::size_t j = 0; j < kInputCount; ++j) {
    if (in.quantities[j]) chain.inputs_used.push_back(j);
  }
  const Linearization lin = linearize_north(chain.plan, chain.sign, chain.base);
  chain.centre = lin.values;
  for (std::size_t i = 0; i < kOutputCount; ++i) {
    if (lin.values[i]) chain.outputs_given.push_back(i);
  }
  ASSERT_EQ(chain.outputs_given.size(), expected_outputs);

  Eigen::VectorXd x(chain.inputs());
  for (std::size_t j = 0; j < chain.inputs_used.size(); ++j)
    x(static_cast<Eigen::Index>(j)) = chain.base[chain.inputs_used[j]];
  Eigen::MatrixXd numerical(chain.values(), chain.inputs());
  const Eigen::NumericalDiff<Chain, Eigen::Central> diff(chain, 1e-10);  // steps of 1e-5 |x|
  diff.df(x, numerical);

  for (std::size_t i = 0; i < chain.outputs_given.size(); ++i) {
    const std::size_t o = chain.outputs_given[i];
    const auto row = static_cast<Eigen::Index>(o);
    // Rounding in f(x +- h) is about eps |f| / h; angles pass through values up to 400 gon.
    const double f_scale =
        output_kind(static_cast<OutputId>(o)) == OutputKind::value ? std::abs(*lin.values[o]) : 400.0;
    for (std::size_t j = 0; j < chain.inputs_used.size(); ++j) {
      const double h = 1e-5 * std::abs(chain.base[chain.inputs_used[j]]);
      const double exact = lin.jacobian(row, static_cast<Eigen::Index>(chain.inputs_used[j]));
      const double approx = numerical(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      EXPECT_NEAR(approx, exact, 1e-6 * std::abs(exact) + 1e-14 * f_scale / h)
          << "d " << output_name(static_cast<OutputId>(o)) << " / d "
          << input_name(static_cast<InputId>(chain.inputs_used[j]));
    }
  }
}

TEST(Jacobian, TrackingCalibrationWithKnownGridBearing) {
  NorthInputs in = paper_table3();
  in.set(InputId::w1t, {0.074801, 1e-6});  // parameter set via (33), (27)
  in.set(InputId::meridian_convergence_gon, {-0.4123, 1e-4});
  in.set(InputId::known_grid_bearing_gon, {134.5, 2e-4});
  // 1+kT/kK, kT/kK, C, C*, dW_E^0, c1..c4, c4T, alpha_K, W, E
  expect_jacobian_matches_central_differences(in, 13);
}

TEST(Jacobian, TorsionAndPendulumWithTrackingCrossCheck) {
  NorthInputs in = paper_table3();
  in.set(InputId::w1t, {0.074801, 1e-6});
  in.set(InputId::w2t, {0.49168, 1e-5});  // sqrt(c2) of NOTES.md's consistent set
  in.set(InputId::e_gon, {0.0123, 5e-4});
  in.set(InputId::meridian_convergence_gon, {0.2, 1e-4});
  // ... + one_plus_kt_kk_torsion, E, azimuth, grid bearing
  expect_jacobian_matches_central_differences(in, 16);
}

TEST(Jacobian, TorsionAndPendulumOnly) {
  NorthInputs in = paper_table3();
  in.erase(InputId::w1k);
  in.erase(InputId::w2k);
  in.set(InputId::w1t, {0.074801, 1e-6});
  in.set(InputId::w2t, {0.49168, 1e-5});
  expect_jacobian_matches_central_differences(in, 12);
}

TEST(Jacobian, KnownConstantsWithAzimuthAndGridBearing) {
  NorthInputs in = paper_printed_constants();
  in.set(InputId::e_gon, {-0.0345, 5e-4});
  in.set(InputId::meridian_convergence_gon, {1.1, 1e-4});
  // 1+kT/kK, kT/kK, C, C*, dW_E^0, alpha_K, W, E, azimuth, grid bearing
  expect_jacobian_matches_central_differences(in, 10);
}

TEST(Jacobian, ScaleAgainstTheCircleWithKnownAzimuth) {
  NorthInputs in = paper_table3();
  in.scale_sign = -1;
  for (const InputId id : {InputId::u1, InputId::u2, InputId::u, InputId::t_m}) {
    in.set(id, {-in.at(id).value, in.at(id).sigma});
  }
  in.set(InputId::known_azimuth_gon, {135.2, 1e-4});
  expect_jacobian_matches_central_differences(in, 8);
}

// Errata 3: the exact partial derivatives of (37), q = w1^2 w2^2 / (w1K^2 w2K^2), are
// +-2q / w; the printed (54) has the w2K term as 2 w1 w2^2 / (w1K^2 w2K^3), a factor w1 off.
TEST(Jacobian, CorrectsThePrintedPartialsOf54) {
  const NorthInputs in = paper_table3();
  const Linearization lin = linearize_north(plan_north(in), 1, in.values());
  const auto d = [&](InputId id) {
    return lin.jacobian(static_cast<Eigen::Index>(at(OutputId::one_plus_kt_kk)), static_cast<Eigen::Index>(at(id)));
  };
  const double w1 = in.at(InputId::w1).value;
  const double w2 = in.at(InputId::w2).value;
  const double w1k = in.at(InputId::w1k).value;
  const double w2k = in.at(InputId::w2k).value;
  const double q = *lin.values[at(OutputId::one_plus_kt_kk)];
  EXPECT_NEAR(d(InputId::w1), 2.0 * q / w1, 1e-12 * q / w1);
  EXPECT_NEAR(d(InputId::w2), 2.0 * q / w2, 1e-12 * q / w2);
  EXPECT_NEAR(d(InputId::w1k), -2.0 * q / w1k, 1e-12 * q / w1k);
  EXPECT_NEAR(d(InputId::w2k), -2.0 * q / w2k, 1e-12 * q / w2k);
  // The first three printed terms agree in magnitude, the fourth does not.
  const double den = w1k * w1k * w2k * w2k;
  EXPECT_NEAR(2.0 * w1 * w2 * w2 / den, std::abs(d(InputId::w1)), 1e-9 * std::abs(d(InputId::w1)));
  EXPECT_NEAR(2.0 * w1 * w1 * w2 / den, std::abs(d(InputId::w2)), 1e-9 * std::abs(d(InputId::w2)));
  EXPECT_NEAR(2.0 * w1 * w1 * w2 * w2 / (den * w1k), std::abs(d(InputId::w1k)), 1e-9 * std::abs(d(InputId::w1k)));
  const double printed_w2k = 2.0 * w1 * w2 * w2 / (den * w2k);
  EXPECT_NEAR(printed_w2k / std::abs(d(InputId::w2k)), 1.0 / w1, 1e-6 / w1);
}

// (57) is right: its partials of C = (alpha_s1 - alpha_s2) / ((u2 - u1)(1 + kT/kK)).
TEST(Jacobian, MatchesThePartialsOf57) {
  const NorthInputs in = paper_table3();
  const Linearization lin = linearize_north(plan_north(in), 1, in.values());
  const auto d = [&](InputId id) {
    return lin.jacobian(static_cast<Eigen::Index>(at(OutputId::c_gon_per_incr)), static_cast<Eigen::Index>(at(id)));
  };
  const double da = in.at(InputId::alpha_s1).value - in.at(InputId::alpha_s2).value;
  const double du = in.at(InputId::u2).value - in.at(InputId::u1).value;
  const double q = *lin.values[at(OutputId::one_plus_kt_kk)];
  EXPECT_NEAR(d(InputId::alpha_s1), 1.0 / (du * q), 1e-12);
  EXPECT_NEAR(d(InputId::alpha_s2), -1.0 / (du * q), 1e-12);
  EXPECT_NEAR(d(InputId::u1), da / (du * du * q), 1e-12);
  EXPECT_NEAR(d(InputId::u2), -da / (du * du * q), 1e-12);
}

// (52) squares the kT/kK and C terms of u and t_m separately, as if they were separate
// inputs; exactly, dW/d(kT/kK) = -C (u - t_m) and dW/dC = -((1 + kT/kK) u - (kT/kK) t_m).
// For the paper's numbers both round to s_W = 1.42e-3 gon; (52) is slightly larger.
TEST(Jacobian, WeisungPartialsAndThePrintedSumOfSquares52) {
  const NorthInputs in = paper_printed_constants();
  const NorthResult r = solve_north(in, {.samples = 0, .seed = 1});
  const double q = 1.08122;
  const double k = q - 1.0;
  const double c = 0.1817;
  const double u = 0.08114;
  const double tm = 0.16707;
  const Linearization lin = linearize_north(r.plan, 1, in.values());
  const auto d = [&](InputId id) {
    return lin.jacobian(static_cast<Eigen::Index>(at(OutputId::w_gon)), static_cast<Eigen::Index>(at(id)));
  };
  EXPECT_NEAR(d(InputId::z), 1.0, 1e-15);
  EXPECT_NEAR(d(InputId::alpha_s), -1.0, 1e-15);
  EXPECT_NEAR(d(InputId::one_plus_kt_kk), -c * (u - tm), 1e-15);
  EXPECT_NEAR(d(InputId::c_gon_per_incr), -(q * u - k * tm), 1e-15);
  EXPECT_NEAR(d(InputId::u), -q * c, 1e-15);
  EXPECT_NEAR(d(InputId::t_m), k * c, 1e-15);
  const double s52 =
      std::sqrt(2e-6 + std::pow(c * u * 3e-5, 2) + std::pow(c * tm * 3e-5, 2) + std::pow(q * u * 1.3e-3, 2) +
                std::pow(k * tm * 1.3e-3, 2) + std::pow(q * c * 1.4e-4, 2) + std::pow(k * c * 4.2e-4, 2));
  const double s_w = r.at(OutputId::w_gon).sigma;
  EXPECT_GT(s52, s_w);
  EXPECT_NEAR(s52, 1.42e-3, 0.005e-3);
  EXPECT_NEAR(s_w, 1.42e-3, 0.005e-3);
}

}  // namespace
}  // namespace gyrod::core::north
