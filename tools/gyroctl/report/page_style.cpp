#include "tools/gyroctl/report/page_style.hpp"

#include <vector>

namespace gyrod::tools::gyroctl::report {

void set_colour(cairo_t* cr, const Rgb& colour, double alpha) {
  cairo_set_source_rgba(cr, colour.r, colour.g, colour.b, alpha);
}

void set_font(cairo_t* cr, Font font, double size_pt) {
  cairo_select_font_face(cr, font == Font::mono ? "DejaVu Sans Mono" : "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         font == Font::sans_bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size_pt);
}

double text_width(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  return extents.x_advance;
}

double draw_text(cairo_t* cr, double x, double y, const std::string& text, Align align) {
  const double width = text_width(cr, text);
  const double left = align == Align::left ? x : align == Align::centre ? x - width / 2 : x - width;
  cairo_move_to(cr, left, y);
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);
  return width;
}

void draw_text_upwards(cairo_t* cr, double x, double y, const std::string& text) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -1.5707963267948966);
  draw_text(cr, 0, 0, text, Align::centre);
  cairo_restore(cr);
}

std::string fit_text(cairo_t* cr, const std::string& text, double width) {
  if (text_width(cr, text) <= width) return text;
  std::string shorter = text;
  while (!shorter.empty() && text_width(cr, shorter + "...") > width) {
    // Drop one code point: its continuation bytes, then its first byte.
    while (!shorter.empty() && (static_cast<unsigned char>(shorter.back()) & 0xC0) == 0x80) shorter.pop_back();
    if (!shorter.empty()) shorter.pop_back();
  }
  return shorter + "...";
}

double draw_wrapped(cairo_t* cr, double x, double y, double width, const std::string& text, double line_gap) {
  std::vector<std::string> words;
  std::string word;
  for (const char c : text) {
    if (c == ' ' || c == '\n') {
      if (!word.empty()) words.push_back(word);
      word.clear();
    } else {
      word += c;
    }
  }
  if (!word.empty()) words.push_back(word);
  std::string line;
  for (const std::string& w : words) {
    const std::string candidate = line.empty() ? w : line + " " + w;
    if (!line.empty() && text_width(cr, candidate) > width) {
      draw_text(cr, x, y, line);
      y += line_gap;
      line = w;
    } else {
      line = candidate;
    }
  }
  if (!line.empty()) {
    draw_text(cr, x, y, fit_text(cr, line, width));
    y += line_gap;
  }
  return y;
}

}  // namespace gyrod::tools::gyroctl::report
