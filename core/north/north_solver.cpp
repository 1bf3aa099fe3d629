#include "core/north/north_solver.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/north/angle_gon.hpp"
#include "core/north/linear_propagation.hpp"
#include "core/north/number_text.hpp"

namespace gyrod::core::north {

namespace {

double value(const NorthInputs& inputs, InputId id) {
  return inputs.at(id).value;
}

// Checks that need the equations rather than one value: they name the fields involved.
void check_before_evaluation(const NorthInputs& inputs, const NorthPlan& plan) {
  using enum InputId;
  if (plan.c == CSource::settings) {
    if (value(inputs, u1) == value(inputs, u2)) {
      throw InputError("u1 and u2 are equal (" + number_text(value(inputs, u1)) +
                       " incr): C from two settings (24) needs two different mean positions; "
                       "turn the alidade by a few increments' worth between the settings");
    }
    if (normalize_difference_gon(value(inputs, alpha_s1) - value(inputs, alpha_s2)) == 0.0) {
      throw InputError("alpha_s1 and alpha_s2 are the same direction (" + number_text(value(inputs, alpha_s1)) +
                       " gon): C from two settings (24) needs two different settings of the scale zero");
    }
  }
  if (plan.parameter_set == ParameterSetSource::torsion || plan.kt_kk == KtKkSource::torsion) {
    const double c4 = std::pow(value(inputs, w1) * value(inputs, w2) / value(inputs, w2t), 2);
    const double c4t = std::pow(value(inputs, w1t), 2);
    if (!(c4 > c4t)) {
      throw InputError("w1, w2, w1t, w2t give c4 = (w1 w2 / w2t)^2 = " + number_text(c4) +
                       " <= c4T = w1t^2 = " + number_text(c4t) +
                       " s^-2, i.e. kT/kK <= 0 in (33); check w1t (tape torsion) and w2t (pendulum)");
    }
  }
}

void check_after_evaluation(const NorthPlan& plan, int scale_sign, const OutputValues<double>& y) {
  const double k = *y[index(OutputId::kt_kk)];
  if (plan.kt_kk == KtKkSource::tracking && k < 0.0) {
    throw InputError("w1, w2, w1k, w2k give kT/kK = " + number_text(k) +
                     " < 0 in (37): tracking must lower the frequency product (w1k w2k < w1 w2), since the "
                     "tape's torsion adds to the directional torque only while the gyro swings freely; "
                     "check that w1k and w2k are the tracking frequencies");
  }
  if (plan.parameter_set == ParameterSetSource::tracking && k == 0.0) {
    throw InputError("w1t: with kT/kK = 0 exactly, c4 from (33) is undefined; leave out w1t");
  }
  if (plan.c == CSource::settings && !(*y[index(OutputId::c_star_gon_per_incr)] > 0.0)) {
    throw InputError("alpha_s1, alpha_s2, u1, u2 give C* = " + number_text(*y[index(OutputId::c_star_gon_per_incr)]) +
                     " gon/incr <= 0 with scale_sign = " + std::to_string(scale_sign) +
                     ": the scale factor is positive, so either scale_sign is " + (scale_sign > 0 ? "-1" : "+1") +
                     " or u1 and u2 (or alpha_s1 and alpha_s2) are swapped");
  }
  for (std::size_t i = 0; i < kOutputCount; ++i) {
    if (y[i] && !std::isfinite(*y[i])) {
      throw InputError(std::string(output_name(static_cast<OutputId>(i))) +
                       " came out non-finite: the inputs are out of range for the equations");
    }
  }
}

std::vector<Contribution> budget_of(const Eigen::MatrixXd& jacobian, std::size_t row, const NorthInputs& inputs) {
  std::vector<Contribution> budget;
  for (std::size_t j = 0; j < kInputCount; ++j) {
    const auto id = static_cast<InputId>(j);
    if (!inputs.has(id)) continue;
    const double d = jacobian(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(j));
    budget.push_back({.input = id, .derivative = d, .contribution = std::abs(d) * inputs.at(id).sigma});
  }
  std::stable_sort(budget.begin(), budget.end(),
                   [](const Contribution& a, const Contribution& b) { return a.contribution > b.contribution; });
  return budget;
}

void add_result_notes(NorthResult& result) {
  for (std::size_t i = 0; i < kOutputCount; ++i) {
    const auto& o = result.outputs[i];
    if (!o || !o->monte_carlo || o->sigma <= 0.0) continue;
    const double ratio = o->monte_carlo->sigma / o->sigma;
    if (std::abs(ratio - 1.0) > 0.1) {
      result.notes.push_back(std::string(output_name(static_cast<OutputId>(i))) +
                             ": Monte Carlo sigma differs from the first-order sigma by " +
                             number_text(std::round((ratio - 1.0) * 1000.0) / 10.0) +
                             " %: the equations are not linear over the input sigmas; trust the Monte Carlo");
    }
  }
  if (result.monte_carlo_rejected > 0) {
    result.notes.push_back(std::to_string(result.monte_carlo_rejected) + " of " +
                           std::to_string(result.monte_carlo_options.samples) +
                           " Monte Carlo samples gave no result: the input sigmas are large for the equations");
  }
  if (const auto* c1 = result.find(OutputId::c1_per_s); c1 && c1->value <= 0.0) {
    result.notes.push_back("c1 <= 0: the frequencies do not fit (31); the parameter set c1..c4 is not physical");
  }
}

}  // namespace

NorthResult solve_north(const NorthInputs& inputs, const MonteCarloOptions& monte_carlo) {
  check_input_values(inputs);
  NorthResult result;
  result.plan = plan_north(inputs);
  result.notes = result.plan.notes;
  result.monte_carlo_options = monte_carlo;
  const int sign = *inputs.scale_sign;
  check_before_evaluation(inputs, result.plan);

  const InputValues<double> x = inputs.values();
  const InputValues<double> s = inputs.sigmas();
  const Linearization lin = linearize_north(result.plan, sign, x);
  check_after_evaluation(result.plan, sign, lin.values);
  const Eigen::VectorXd sigma = propagate_sigmas(lin.jacobian, s);
  const MonteCarloResult mc = monte_carlo_north(result.plan, sign, x, s, lin.values, monte_carlo);
  result.monte_carlo_samples = mc.samples;
  result.monte_carlo_rejected = mc.rejected;

  for (std::size_t i = 0; i < kOutputCount; ++i) {
    if (!lin.values[i]) continue;
    const double sigma_i = sigma(static_cast<Eigen::Index>(i));
    if (!std::isfinite(sigma_i)) {
      throw InputError(std::string(output_name(static_cast<OutputId>(i))) +
                       ": its sigma came out non-finite; check the input sigmas");
    }
    result.outputs[i] = OutputEstimate{.value = *lin.values[i],
                                       .sigma = sigma_i,
                                       .budget = budget_of(lin.jacobian, i, inputs),
                                       .monte_carlo = mc.outputs[i]};
  }
  add_result_notes(result);
  return result;
}

}  // namespace gyrod::core::north
