#pragma once
// A report as pages and figures, independent of the output: the PDF gets every page
// (A4, in order), --svg and --png get every figure on its own surface and every page.
// Pages and figures are drawing functions, so the same code draws all outputs.

#include <functional>
#include <string>
#include <vector>

#include <cairo.h>

#include "tools/gyroctl/report/plot_frame.hpp"

namespace gyrod::tools::gyroctl::report {

struct PageContext {
  int number = 1;  ///< 1-based
  int count = 1;
  std::string footer;  ///< the same on every page: what drew it, from where, when
};

struct Page {
  std::string name;  ///< for --svg/--png: "<id>-page-1"
  std::function<void(cairo_t*, const PageContext&)> draw;
};

struct Figure {
  std::string name;  ///< file name without extension, e.g. "20250301-101502-gyro-swing"
  double width_pt = 0;
  double height_pt = 0;
  std::function<void(cairo_t*, const Rect&)> draw;
};

struct ReportDocument {
  std::string footer;
  std::vector<Page> pages;
  std::vector<Figure> figures;
};

/// Writes every page into one PDF (whole or not at all: FILE.partial, then renamed).
/// Throws SystemError if it cannot be written, InputError if FILE exists and !force.
void write_pdf(const ReportDocument& document, const std::string& path, bool force);
/// One SVG (or PNG at `dpi`) per figure and per page in `directory` (created if need be).
/// Returns the files written.
std::vector<std::string> write_svgs(const ReportDocument& document, const std::string& directory);
std::vector<std::string> write_pngs(const ReportDocument& document, const std::string& directory, double dpi);

/// Draws the footer of a page (the context's text and "page N of M").
void draw_footer(cairo_t* cr, const PageContext& page);

}  // namespace gyrod::tools::gyroctl::report
