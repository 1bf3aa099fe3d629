#pragma once
// The capture code's logging seam: a callback the daemon routes to the journal and
// tests collect. Never called per frame (corrupt-frame storms are summarised).

#include <functional>
#include <string_view>

namespace gyrod::capture {

enum class LogLevel { debug, info, notice, warning, error };

/// Called from the capture thread and from a fake device's driver thread: must be
/// thread-safe and return quickly. An empty sink discards everything.
using LogSink = std::function<void(LogLevel level, std::string_view message)>;

[[nodiscard]] std::string_view to_string(LogLevel level);

/// printf-style helper: formats into a stack buffer and forwards to `sink` if it is set.
void logf(const LogSink& sink, LogLevel level, const char* format, ...) __attribute__((format(printf, 3, 4)));

}  // namespace gyrod::capture
