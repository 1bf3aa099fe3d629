#pragma once
// The report's plot kinds, one file each: each draws one figure of one measurement into
// a rectangle (on a page, or alone on an SVG/PNG surface). All take what the journal
// holds and what measurement_analysis computed from it; none computes anything else.

#include <cairo.h>

#include "tools/gyroctl/report/measurement_analysis.hpp"
#include "tools/gyroctl/report/measurement_journal.hpp"
#include "tools/gyroctl/report/plot_frame.hpp"

namespace gyrod::tools::gyroctl::report {

/// The samples against time with the fitted main term and the mean (swing_plot.cpp).
void draw_swing_plot(cairo_t* cr, const Rect& where, const MeasurementJournal& journal, const MeasurementAnalysis& a);
/// A few seconds of the samples minus the main term, with the fitted overtone (overtone_plot.cpp).
void draw_overtone_plot(cairo_t* cr, const Rect& where, const MeasurementJournal& journal,
                        const MeasurementAnalysis& a);
/// Residuals against time, rejected frames marked, the adequacy verdict (residual_plot.cpp).
void draw_residual_plot(cairo_t* cr, const Rect& where, const MeasurementJournal& journal,
                        const MeasurementAnalysis& a);
/// The running mean ± sigma with the target band and "you may stop" (running_mean_plot.cpp).
void draw_running_mean_plot(cairo_t* cr, const Rect& where, const MeasurementJournal& journal,
                            const MeasurementAnalysis& a);
/// The amplitude spectrum of the residual of the main term (spectrum_plot.cpp).
void draw_spectrum_plot(cairo_t* cr, const Rect& where, const MeasurementJournal& journal,
                        const MeasurementAnalysis& a);
/// A small swing without labels, for the set page (thumbnail_plot.cpp).
void draw_thumbnail(cairo_t* cr, const Rect& where, const MeasurementAnalysis& a);

}  // namespace gyrod::tools::gyroctl::report
