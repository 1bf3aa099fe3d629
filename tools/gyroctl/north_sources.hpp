#pragma once
// In words, which equations produced the constants: for the table and the JSON.

#include <string>

#include "core/north/north_plan.hpp"

namespace gyrod::tools::gyroctl {

[[nodiscard]] std::string kt_kk_source_text(const core::north::NorthPlan& plan);
[[nodiscard]] std::string c_source_text(const core::north::NorthPlan& plan);
[[nodiscard]] std::string parameter_set_source_text(const core::north::NorthPlan& plan);  ///< "" if none
[[nodiscard]] std::string e_source_text(const core::north::NorthPlan& plan);              ///< "" if none

}  // namespace gyrod::tools::gyroctl
