#pragma once
// Monte Carlo propagation, the cross-check of the first-order propagation: every input
// drawn from its normal distribution (independent, as in (51)-(58)), the whole chain
// evaluated per sample. Deterministic for a given seed (std::mt19937_64 and the
// standard library's normal distribution).

#include <cstddef>
#include <cstdint>
#include <optional>

#include "core/north/north_model.hpp"

namespace gyrod::core::north {

struct MonteCarloOptions {
  std::size_t samples = 100000;  ///< 0: no Monte Carlo
  std::uint64_t seed = 1;
};

struct MonteCarloEstimate {
  double mean = 0.0;  ///< directions in [0, 400), differences in (-200, 200]
  double sigma = 0.0;
};

struct MonteCarloResult {
  std::array<std::optional<MonteCarloEstimate>, kOutputCount> outputs{};
  std::size_t samples = 0;   ///< samples that gave every result
  std::size_t rejected = 0;  ///< samples with a non-finite result (e.g. u1 = u2 drawn)
};

/// Draws inputs around `values` with `sigmas`; angles are averaged as deviations from
/// `nominal`, so a result near 0 / 400 gon does not tear the distribution apart.
[[nodiscard]] MonteCarloResult monte_carlo_north(const NorthPlan& plan, int scale_sign,
                                                 const InputValues<double>& values, const InputValues<double>& sigmas,
                                                 const OutputValues<double>& nominal, const MonteCarloOptions& options);

}  // namespace gyrod::core::north
