#pragma once
// Ownership of cairo's objects (RAII), and cairo's errors as exceptions: a surface or
// context in an error state (a file that cannot be written, no memory) throws
// SystemError naming what was being drawn.

#include <memory>
#include <string>

#include <cairo.h>

namespace gyrod::tools::gyroctl::report {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* surface) const { cairo_surface_destroy(surface); }
};
struct ContextDeleter {
  void operator()(cairo_t* context) const { cairo_destroy(context); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

/// Throws SystemError("WHAT: cairo's reason") if `surface` is in an error state.
void check_surface(cairo_surface_t* surface, const std::string& what);
/// Throws SystemError if `context` is in an error state.
void check_context(cairo_t* context, const std::string& what);
/// A context on `surface` (checked).
[[nodiscard]] Context make_context(cairo_surface_t* surface, const std::string& what);

}  // namespace gyrod::tools::gyroctl::report
