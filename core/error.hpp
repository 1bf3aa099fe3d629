#pragma once
// gyrod's one error idiom: a function that cannot do what it was asked throws one of
// these; the message names the bad input and, where there is one, the fix. Callers
// at the edges (main, the capture loop, the socket server) catch, log with context
// (device, frame, path) and decide. Expected per-frame outcomes (no pointer in this
// frame, a corrupt MJPEG buffer) are not errors: they are values with a reason.
// The syscall seam in capture/ keeps the kernel's convention (-1 and errno) because it
// mimics the kernel; the layer above it turns failures into these exceptions or states.

#include <stdexcept>
#include <string>

namespace gyrod {

/// Bad input from a user, a file or a client: names the field and what is expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A failed system call or library call, with errno (0 if none) and context.
class SystemError : public std::runtime_error {
 public:
  SystemError(const std::string& what, int error_number) : std::runtime_error(what), error_number_(error_number) {}
  [[nodiscard]] int error_number() const noexcept { return error_number_; }

 private:
  int error_number_;
};

}  // namespace gyrod
