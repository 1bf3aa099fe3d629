#pragma once
// `gyroctl north` without --json: the results as a table a surveyor reads in the
// field: value, first-order sigma and Monte Carlo sigma per result, then the budget of
// s_W, largest contribution first, with each input's share of s_W^2.

#include <string>

#include "core/north/north_solver.hpp"

namespace gyrod::tools::gyroctl {

[[nodiscard]] std::string north_result_table(const core::north::NorthResult& result,
                                             const core::north::NorthInputs& inputs);

}  // namespace gyrod::tools::gyroctl
