#pragma once
// A measurement's two A4 pages and its figures. Page 1: the result as `gyroctl results`
// shows it, the swing with the fit, the residuals, the running mean and the target.
// Page 2: the overtone and the residual spectrum, the parameters with sigma, state,
// frames and readout, metadata and the journal's events.

#include <memory>

#include "tools/gyroctl/report/measurement_analysis.hpp"
#include "tools/gyroctl/report/measurement_journal.hpp"
#include "tools/gyroctl/report/report_document.hpp"

namespace gyrod::tools::gyroctl::report {

struct MeasurementReport {
  MeasurementJournal journal;
  MeasurementAnalysis analysis;
};

/// Appends the pages and the figures (named "<id>-swing", "<id>-residuals", ...).
void add_measurement_pages(ReportDocument& document, std::shared_ptr<const MeasurementReport> measurement);

/// Page header: the title at the top margin, a line under it; returns the y below.
double draw_page_title(cairo_t* cr, const std::string& title, const std::string& subtitle);

}  // namespace gyrod::tools::gyroctl::report
