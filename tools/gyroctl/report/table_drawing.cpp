#include "tools/gyroctl/report/table_drawing.hpp"

#include <algorithm>

#include "tools/gyroctl/report/page_style.hpp"

namespace gyrod::tools::gyroctl::report {

namespace {
constexpr double kColumnGap = 9.0;
}

double draw_table(cairo_t* cr, double x, double y, double width, const TableRow& header,
                  const std::vector<TableRow>& rows, const std::vector<bool>& right) {
  const std::size_t columns = header.size();
  double size = style::kTextPt;
  std::vector<double> widths(columns, 0.0);
  for (;; size -= 0.25) {
    std::fill(widths.begin(), widths.end(), 0.0);
    set_font(cr, Font::sans_bold, size);
    for (std::size_t c = 0; c < columns; ++c) widths[c] = text_width(cr, header[c]);
    set_font(cr, Font::sans, size);
    for (const auto& row : rows) {
      for (std::size_t c = 0; c < columns && c < row.size(); ++c)
        widths[c] = std::max(widths[c], text_width(cr, row[c]));
    }
    double total = kColumnGap * static_cast<double>(columns - 1);
    for (const double w : widths) total += w;
    if (total <= width || size <= 5.5) break;
  }
  const double gap = size * 1.35;
  const auto draw_row = [&](const TableRow& row, Font font) {
    set_font(cr, font, size);
    double cx = x;
    for (std::size_t c = 0; c < columns; ++c) {
      const std::string cell = c < row.size() ? row[c] : "";
      const bool at_right = c < right.size() && right[c];
      draw_text(cr, at_right ? cx + widths[c] : cx, y, cell, at_right ? Align::right : Align::left);
      cx += widths[c] + kColumnGap;
    }
    y += gap;
  };
  set_colour(cr, style::kInk);
  draw_row(header, Font::sans_bold);
  // A hairline under the header.
  set_colour(cr, style::kAxis);
  cairo_set_line_width(cr, 0.4);
  cairo_move_to(cr, x, y - gap + 2.5);
  cairo_line_to(cr,
                x + std::min(width,
                             [&] {
                               double total = kColumnGap * static_cast<double>(columns - 1);
                               for (const double w : widths) total += w;
                               return total;
                             }()),
                y - gap + 2.5);
  cairo_stroke(cr);
  set_colour(cr, style::kInk);
  for (const auto& row : rows) draw_row(row, Font::sans);
  return y;
}

double draw_key_values(cairo_t* cr, double x, double y, double width, double key_width,
                       const std::vector<KeyValue>& rows) {
  set_colour(cr, style::kInk);
  for (const auto& [key, value] : rows) {
    set_font(cr, Font::sans_bold, style::kTextPt);
    draw_text(cr, x, y, fit_text(cr, key, key_width - 4));
    set_font(cr, Font::sans, style::kTextPt);
    y = draw_wrapped(cr, x + key_width, y, width - key_width, value.empty() ? "-" : value, style::kLineGapPt);
  }
  return y;
}

double draw_heading(cairo_t* cr, double x, double y, const std::string& text) {
  set_colour(cr, style::kInk);
  set_font(cr, Font::sans_bold, 9.5);
  draw_text(cr, x, y, text);
  return y + 13.0;
}

}  // namespace gyrod::tools::gyroctl::report
