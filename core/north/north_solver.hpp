#pragma once
// A north determination from one measurement set: the plan (which equations the
// inputs allow), the values, their first-order sigmas with each input's contribution
// (the budget), and the Monte Carlo cross-check. The entry point of gyroctl north.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/north/monte_carlo.hpp"
#include "core/north/north_inputs.hpp"
#include "core/north/north_model.hpp"
#include "core/north/north_plan.hpp"

namespace gyrod::core::north {

/// One input's share of a result's sigma: contribution = |derivative| * sigma of the input.
struct Contribution {
  InputId input = InputId::w1;
  double derivative = 0.0;    ///< d(result)/d(input), in result unit per input unit
  double contribution = 0.0;  ///< in the result's unit; their squares add up to sigma^2
};

struct OutputEstimate {
  double value = 0.0;
  double sigma = 0.0;                ///< first order, exact Jacobian
  std::vector<Contribution> budget;  ///< every input given, largest contribution first
  std::optional<MonteCarloEstimate> monte_carlo;
};

struct NorthResult {
  NorthPlan plan;
  std::array<std::optional<OutputEstimate>, kOutputCount> outputs{};
  MonteCarloOptions monte_carlo_options;
  std::size_t monte_carlo_samples = 0;   ///< samples that gave a result
  std::size_t monte_carlo_rejected = 0;  ///< samples that gave a non-finite result
  std::vector<std::string> notes;        ///< the plan's notes, then warnings on the results

  [[nodiscard]] const OutputEstimate* find(OutputId id) const {
    const auto& o = outputs[static_cast<std::size_t>(id)];
    return o ? &*o : nullptr;
  }
  /// The result `id`; std::out_of_range if the plan did not give it.
  [[nodiscard]] const OutputEstimate& at(OutputId id) const {
    const auto& o = outputs[static_cast<std::size_t>(id)];
    if (!o) throw std::out_of_range(std::string(output_name(id)) + " was not computed");
    return *o;
  }
};

/// Throws InputError for bad input: a missing, partial or ambiguous quantity, a bad
/// value, u1 = u2, alpha_s1 = alpha_s2, frequencies giving kT/kK < 0, settings that
/// contradict scale_sign. Never returns a non-finite number.
[[nodiscard]] NorthResult solve_north(const NorthInputs& inputs, const MonteCarloOptions& monte_carlo = {});

}  // namespace gyrod::core::north
