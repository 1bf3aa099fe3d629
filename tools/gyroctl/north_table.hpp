#pragma once
// `gyroctl north` without --json: the results as a table a surveyor reads in the
// field: value, first-order sigma and Monte Carlo sigma per result, then the budget of
// s_W, largest contribution first, with each input's share of s_W^2.

#include <string>

#include "core/north/north_solver.hpp"

namespace gyrod::tools::gyroctl {

/// A result's value with enough decimals that the last is about a hundredth of its sigma.
[[nodiscard]] std::string north_value_text(double value, double sigma);
/// A sigma as the table prints it ("1.42e-03").
[[nodiscard]] std::string north_sigma_text(double sigma);
/// An input's share of sigma^2 ("49.8 %", "<0.1 %").
[[nodiscard]] std::string north_share_text(double contribution, double sigma);

[[nodiscard]] std::string north_result_table(const core::north::NorthResult& result,
                                             const core::north::NorthInputs& inputs);

}  // namespace gyrod::tools::gyroctl
