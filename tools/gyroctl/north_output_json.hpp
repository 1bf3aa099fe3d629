#pragma once
// `gyroctl north --json`: every result as "<key>": value with its "<key>_sigma" twin,
// the budget of s_W, and the Monte Carlo cross-check (docs/north.md, "Output").

#include <nlohmann/json.hpp>

#include "core/north/north_solver.hpp"

namespace gyrod::tools::gyroctl {

[[nodiscard]] nlohmann::ordered_json north_result_to_json(const core::north::NorthResult& result);

}  // namespace gyrod::tools::gyroctl
