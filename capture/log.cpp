#include "capture/log.hpp"

#include <cstdarg>
#include <cstdio>

namespace gyrod::capture {

std::string_view to_string(LogLevel level) {
  switch (level) {
    case LogLevel::debug:
      return "debug";
    case LogLevel::info:
      return "info";
    case LogLevel::notice:
      return "notice";
    case LogLevel::warning:
      return "warning";
    case LogLevel::error:
      return "error";
  }
  return "?";
}

void logf(const LogSink& sink, LogLevel level, const char* format, ...) {
  if (!sink) return;
  char message[1024];
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(message, sizeof message, format, args);
  va_end(args);
  if (n < 0) return;
  sink(level, std::string_view(message, static_cast<std::size_t>(n) < sizeof message ? static_cast<std::size_t>(n)
                                                                                     : sizeof message - 1));
}

}  // namespace gyrod::capture
