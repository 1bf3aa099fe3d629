#include "daemon/log.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>

#include <sys/stat.h>
#include <unistd.h>

namespace gyrod::daemon::log {

namespace {

std::atomic<bool> to_journal{false};
std::atomic<int> threshold{static_cast<int>(Level::info)};

const char* word(Level level) {
  switch (level) {
    case Level::error:
      return "error: ";
    case Level::warning:
      return "warning: ";
    case Level::notice:
    case Level::info:
      return "";
    case Level::debug:
      break;
  }
  return "debug: ";
}

}  // namespace

void init() {
  // systemd sets JOURNAL_STREAM to "dev:inode" of the stream it connected to stderr.
  const char* stream = std::getenv("JOURNAL_STREAM");
  struct stat st {};
  if (stream == nullptr || ::fstat(STDERR_FILENO, &st) != 0) return;
  unsigned long long dev = 0;
  unsigned long long ino = 0;
  if (std::sscanf(stream, "%llu:%llu", &dev, &ino) == 2 && dev == st.st_dev && ino == st.st_ino) {
    to_journal = true;
  }
}

void set_threshold(Level level) {
  threshold = static_cast<int>(level);
}

void write_capture(capture::LogLevel level, std::string_view message) {
  const Level to = [level] {
    switch (level) {
      case capture::LogLevel::debug:
        return Level::debug;
      case capture::LogLevel::info:
        return Level::info;
      case capture::LogLevel::notice:
        return Level::notice;
      case capture::LogLevel::warning:
        return Level::warning;
      case capture::LogLevel::error:
        break;
    }
    return Level::error;
  }();
  write(to, "%.*s", static_cast<int>(message.size()), message.data());
}

void vwrite(Level level, const char* format, va_list args) {
  if (static_cast<int>(level) > threshold.load(std::memory_order_relaxed)) return;
  constexpr std::size_t kMaxLine = 1024;
  char line[kMaxLine];
  int n = to_journal ? std::snprintf(line, kMaxLine, "<%d>", static_cast<int>(level))
                     : std::snprintf(line, kMaxLine, "gyrod: %s", word(level));
  if (n < 0) return;
  auto used = static_cast<std::size_t>(n);
  const int m = std::vsnprintf(line + used, kMaxLine - used, format, args);
  if (m < 0) return;
  used = std::min(used + static_cast<std::size_t>(m), kMaxLine - 2);
  line[used++] = '\n';
  // One write per line keeps lines from different threads whole.
  [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, line, used);
}

void write(Level level, const char* format, ...) {
  va_list args;
  va_start(args, format);
  vwrite(level, format, args);
  va_end(args);
}

}  // namespace gyrod::daemon::log
