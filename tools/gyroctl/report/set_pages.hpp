#pragma once
// The pages of a measurement set (the file `gyroctl export` writes and `gyroctl north`
// reads): the calibration constants, gyro north alpha_K and the gyro azimuth W with
// their sigmas, the budget of s_W largest first, one line and a thumbnail per
// measurement the set came from, and every input as a table (value, sigma, unit, which
// result it came from), so that the page alone lets a checker recompute the result.

#include <map>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "core/north/north_solver.hpp"
#include "tools/gyroctl/report/measurement_pages.hpp"
#include "tools/gyroctl/report/report_document.hpp"

namespace gyrod::tools::gyroctl::report {

struct SetReport {
  std::string file;                 ///< the set's file name as given
  nlohmann::json set;               ///< the file's JSON (meta included)
  core::north::NorthInputs inputs;  ///< as gyroctl north read them
  core::north::NorthResult result;
  /// role (tape_zero, gyro1, ...) -> the measurement, when its journal was found
  std::map<std::string, std::shared_ptr<const MeasurementReport>> measurements;
  std::map<std::string, std::string> missing;  ///< role -> why its journal is not shown
};

/// Appends the set's pages (named "<set>-page-N").
void add_set_pages(ReportDocument& document, std::shared_ptr<const SetReport> set);

/// The set's roles in the order of the calibration: tape_zero, gyro1, gyro2, tracking, azimuth.
[[nodiscard]] const std::vector<std::string>& set_roles();
/// Which role an input comes from in gyrod's export ("" when entered or from the config).
[[nodiscard]] std::string role_of_input(core::north::InputId id);

}  // namespace gyrod::tools::gyroctl::report
