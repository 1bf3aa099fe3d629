#include "tools/gyroctl/report/report_document.hpp"

#include <cerrno>
#include <cmath>
#include <filesystem>

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include "core/error.hpp"
#include "tools/gyroctl/report/cairo_handles.hpp"
#include "tools/gyroctl/report/page_style.hpp"

namespace gyrod::tools::gyroctl::report {

namespace {

namespace fs = std::filesystem;

void white(cairo_t* cr, double width, double height) {
  cairo_save(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_rectangle(cr, 0, 0, width, height);
  cairo_fill(cr);
  cairo_restore(cr);
}

void make_directory(const std::string& directory) {
  std::error_code error;
  fs::create_directories(directory, error);
  if (error || !fs::is_directory(directory)) {
    throw SystemError("cannot create the directory " + directory + ": " + error.message(),
                      error ? error.value() : ENOTDIR);
  }
}

PageContext context_of(const ReportDocument& d, std::size_t i) {
  return {static_cast<int>(i) + 1, static_cast<int>(d.pages.size()), d.footer};
}

}  // namespace

void draw_footer(cairo_t* cr, const PageContext& page) {
  cairo_save(cr);
  set_colour(cr, style::kAxis);
  set_font(cr, Font::sans, style::kSmallPt);
  const double y = style::kPageHeightPt - style::kMarginPt * 0.55;
  const std::string number = "page " + std::to_string(page.number) + " of " + std::to_string(page.count);
  const double right = style::kPageWidthPt - style::kMarginPt;
  draw_text(cr, right, y, number, Align::right);
  draw_text(cr, style::kMarginPt, y, fit_text(cr, page.footer, right - style::kMarginPt - text_width(cr, number) - 12));
  cairo_restore(cr);
}

void write_pdf(const ReportDocument& document, const std::string& path, bool force) {
  std::error_code error;
  if (!force && fs::exists(path, error)) {
    throw InputError("-o " + path + ": the file exists; choose another name or add --force");
  }
  const std::string partial = path + ".partial";
  {
    Surface surface(cairo_pdf_surface_create(partial.c_str(), style::kPageWidthPt, style::kPageHeightPt));
    check_surface(surface.get(), "cannot write " + partial);
    cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, "gyroctl report (gyrod)");
    Context cr = make_context(surface.get(), "drawing " + partial);
    for (std::size_t i = 0; i < document.pages.size(); ++i) {
      white(cr.get(), style::kPageWidthPt, style::kPageHeightPt);
      document.pages[i].draw(cr.get(), context_of(document, i));
      check_context(cr.get(), "drawing page " + std::to_string(i + 1) + " of " + partial);
      cairo_show_page(cr.get());
    }
    cr.reset();
    cairo_surface_finish(surface.get());
    check_surface(surface.get(), "cannot write " + partial);
  }
  fs::rename(partial, path, error);
  if (error) {
    fs::remove(partial, error);
    throw SystemError("cannot create " + path, EIO);
  }
}

std::vector<std::string> write_svgs(const ReportDocument& document, const std::string& directory) {
  make_directory(directory);
  std::vector<std::string> written;
  const auto one = [&](const std::string& name, double width, double height, const auto& draw) {
    const std::string path = (fs::path(directory) / (name + ".svg")).string();
    Surface surface(cairo_svg_surface_create(path.c_str(), width, height));
    check_surface(surface.get(), "cannot write " + path);
    cairo_svg_surface_restrict_to_version(surface.get(), CAIRO_SVG_VERSION_1_2);
    Context cr = make_context(surface.get(), "drawing " + path);
    white(cr.get(), width, height);
    draw(cr.get());
    check_context(cr.get(), "drawing " + path);
    cr.reset();
    cairo_surface_finish(surface.get());
    check_surface(surface.get(), "cannot write " + path);
    written.push_back(path);
  };
  for (const Figure& f : document.figures) {
    one(f.name, f.width_pt, f.height_pt, [&](cairo_t* cr) { f.draw(cr, Rect{4, 4, f.width_pt - 8, f.height_pt - 8}); });
  }
  for (std::size_t i = 0; i < document.pages.size(); ++i) {
    one(document.pages[i].name, style::kPageWidthPt, style::kPageHeightPt,
        [&](cairo_t* cr) { document.pages[i].draw(cr, context_of(document, i)); });
  }
  return written;
}

std::vector<std::string> write_pngs(const ReportDocument& document, const std::string& directory, double dpi) {
  make_directory(directory);
  std::vector<std::string> written;
  const double scale = dpi / 72.0;
  const auto one = [&](const std::string& name, double width, double height, const auto& draw) {
    const std::string path = (fs::path(directory) / (name + ".png")).string();
    Surface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(std::ceil(width * scale)),
                                               static_cast<int>(std::ceil(height * scale))));
    check_surface(surface.get(), "drawing " + path);
    Context cr = make_context(surface.get(), "drawing " + path);
    cairo_scale(cr.get(), scale, scale);
    white(cr.get(), width, height);
    draw(cr.get());
    check_context(cr.get(), "drawing " + path);
    cr.reset();
    cairo_surface_flush(surface.get());
    const cairo_status_t status = cairo_surface_write_to_png(surface.get(), path.c_str());
    if (status != CAIRO_STATUS_SUCCESS) {
      throw SystemError("cannot write " + path + ": " + cairo_status_to_string(status), EIO);
    }
    written.push_back(path);
  };
  for (const Figure& f : document.figures) {
    one(f.name, f.width_pt, f.height_pt, [&](cairo_t* cr) { f.draw(cr, Rect{4, 4, f.width_pt - 8, f.height_pt - 8}); });
  }
  for (std::size_t i = 0; i < document.pages.size(); ++i) {
    one(document.pages[i].name, style::kPageWidthPt, style::kPageHeightPt,
        [&](cairo_t* cr) { document.pages[i].draw(cr, context_of(document, i)); });
  }
  return written;
}

}  // namespace gyrod::tools::gyroctl::report
