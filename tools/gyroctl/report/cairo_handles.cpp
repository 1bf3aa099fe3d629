#include "tools/gyroctl/report/cairo_handles.hpp"

#include <cerrno>

#include "core/error.hpp"

namespace gyrod::tools::gyroctl::report {

void check_surface(cairo_surface_t* surface, const std::string& what) {
  const cairo_status_t status = cairo_surface_status(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    const int error = status == CAIRO_STATUS_WRITE_ERROR ? EIO : status == CAIRO_STATUS_NO_MEMORY ? ENOMEM : EINVAL;
    throw SystemError(what + ": " + cairo_status_to_string(status), error);
  }
}

void check_context(cairo_t* context, const std::string& what) {
  const cairo_status_t status = cairo_status(context);
  if (status != CAIRO_STATUS_SUCCESS) throw SystemError(what + ": " + cairo_status_to_string(status), EINVAL);
}

Context make_context(cairo_surface_t* surface, const std::string& what) {
  check_surface(surface, what);
  Context context(cairo_create(surface));
  check_context(context.get(), what);
  return context;
}

}  // namespace gyrod::tools::gyroctl::report
