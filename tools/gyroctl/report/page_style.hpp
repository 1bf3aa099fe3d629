#pragma once
// The report's look in one place: A4 in points, margins, fonts (DejaVu, from Debian's
// fonts-dejavu-core, found by fontconfig), sizes readable in print, and a few quiet
// colours: data grey, the fit dark blue, what needs attention red.

#include <string>

#include <cairo.h>

namespace gyrod::tools::gyroctl::report {

struct Rgb {
  double r, g, b;
};

namespace style {
inline constexpr double kPageWidthPt = 595.276;  // A4, 210 mm
inline constexpr double kPageHeightPt = 841.89;  // 297 mm
inline constexpr double kMarginPt = 42.0;
inline constexpr double kContentWidthPt = kPageWidthPt - 2 * kMarginPt;
inline constexpr double kTitlePt = 13.0;
inline constexpr double kTextPt = 8.5;
inline constexpr double kSmallPt = 7.0;
inline constexpr double kTickPt = 7.0;
inline constexpr double kLabelPt = 8.0;
inline constexpr double kLineGapPt = 11.0;  // baseline to baseline at kTextPt

inline constexpr Rgb kInk{0.10, 0.10, 0.10};
inline constexpr Rgb kAxis{0.25, 0.25, 0.25};
inline constexpr Rgb kData{0.55, 0.55, 0.55};
inline constexpr Rgb kFit{0.05, 0.25, 0.60};
inline constexpr Rgb kOvertone{0.00, 0.50, 0.30};
inline constexpr Rgb kAttention{0.80, 0.10, 0.10};
inline constexpr Rgb kBand{0.80, 0.86, 0.95};
inline constexpr Rgb kTarget{0.10, 0.55, 0.25};
}  // namespace style

enum class Font { sans, sans_bold, mono };

void set_colour(cairo_t* cr, const Rgb& colour, double alpha = 1.0);
void set_font(cairo_t* cr, Font font, double size_pt);

enum class Align { left, centre, right };
/// Draws `text` (UTF-8) with its baseline at y, aligned at x. Returns its width.
double draw_text(cairo_t* cr, double x, double y, const std::string& text, Align align = Align::left);
/// Draws `text` turned by -90 degrees (reading upwards), centred on (x, y).
void draw_text_upwards(cairo_t* cr, double x, double y, const std::string& text);
[[nodiscard]] double text_width(cairo_t* cr, const std::string& text);
/// `text` shortened with "..." to at most `width` points.
[[nodiscard]] std::string fit_text(cairo_t* cr, const std::string& text, double width);
/// Draws `text` in lines of at most `width` points (breaking at spaces); returns the y
/// of the next line's baseline.
double draw_wrapped(cairo_t* cr, double x, double y, double width, const std::string& text, double line_gap);

}  // namespace gyrod::tools::gyroctl::report
