#pragma once
// gyrod's log: one line per event on stderr. Under systemd (JOURNAL_STREAM set, stderr
// connected to the journal) each line carries the sd-daemon priority prefix ("<3>"),
// so `journalctl -p err -u gyrod` works; on a terminal the prefix is a word instead.
// Thread-safe: each line is one write(2) of at most kMaxLine bytes. No allocation.

#include <cstdarg>
#include <string_view>

#include "capture/log.hpp"

namespace gyrod::daemon::log {

enum class Level { error = 3, warning = 4, notice = 5, info = 6, debug = 7 };

/// Decides once whether stderr is the journal; called by main, harmless to skip.
void init();
/// Lines below `level` are not written (default: info).
void set_threshold(Level level);

[[gnu::format(printf, 2, 3)]] void write(Level level, const char* format, ...);
void vwrite(Level level, const char* format, va_list args);
/// A capture::LogSink: the capture code's (and the thread names') messages, at their level.
void write_capture(capture::LogLevel level, std::string_view message);

#define GYROD_LOG_FN(name, level)                                           \
  [[gnu::format(printf, 1, 2)]] inline void name(const char* format, ...) { \
    va_list args;                                                           \
    va_start(args, format);                                                 \
    vwrite(level, format, args);                                            \
    va_end(args);                                                           \
  }
GYROD_LOG_FN(error, Level::error)
GYROD_LOG_FN(warning, Level::warning)
GYROD_LOG_FN(notice, Level::notice)
GYROD_LOG_FN(info, Level::info)
GYROD_LOG_FN(debug, Level::debug)
#undef GYROD_LOG_FN

}  // namespace gyrod::daemon::log
