#pragma once
// Tables on the report's pages: a grid of text with a header row (columns as wide as
// their widest cell, the type made smaller until the table fits the width), and
// key-value lists whose values wrap. Both return the y below what they drew.

#include <string>
#include <utility>
#include <vector>

#include <cairo.h>

namespace gyrod::tools::gyroctl::report {

using TableRow = std::vector<std::string>;

/// `header` in bold, then `rows`; columns left-aligned, right-aligned where `right[c]`.
double draw_table(cairo_t* cr, double x, double y, double width, const TableRow& header,
                  const std::vector<TableRow>& rows, const std::vector<bool>& right = {});

using KeyValue = std::pair<std::string, std::string>;
/// Keys in a column `key_width` wide, values wrapping in the rest.
double draw_key_values(cairo_t* cr, double x, double y, double width, double key_width,
                       const std::vector<KeyValue>& rows);

/// A section heading; returns the y of the first line below it.
double draw_heading(cairo_t* cr, double x, double y, const std::string& text);

}  // namespace gyrod::tools::gyroctl::report
